"""Command ``predict``: a measured OOR spectrum grown by a store's ETC (docs/wear_and_etc.md §8).

User errors (missing store or file, unknown wheel or case, bad OOR file) print one line on
stderr and exit with code 2.
"""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path
from typing import List, Optional

import typer

from tramwear_cli.commands.common import add_command
from tramwear_cli.commands.run_cmds import EXIT_FAILED_UNITS, EXIT_INTERRUPTED, _fail
from tramwear_cli.scenario.orders import format_orders
from tramwear_cli.wheels import WHEELS

CONDITION_NOTE = ("E is the growth per revolution in this store's condition only; use --share for the "
                  "fraction of the route run in it. ")
JENDEL_NOTE = (
    "Absolute rates inherit the wear map's uncertainty: the built-in Jendel map is quoted with coefficient "
    "ranges up to a factor of ten per region and puts the inner tread at R = 60 m on its K2/K3 boundary, "
    "which makes the growth far faster than seen in service; bring a calibrated map (contact.wear_map) for "
    "absolute distances."
)


def caveat(wear_map: str) -> str:
    """The note printed with every prediction: the condition, and the map's uncertainty."""
    if wear_map == "jendel":
        return CONDITION_NOTE + JENDEL_NOTE
    return CONDITION_NOTE + (f"Absolute rates are as good as the wear map {wear_map}; the orders that grow and "
                             "their ranking are more robust than the distances.")


def predict(
    store: Path = typer.Argument(..., help="Result store with the ETC units of the wheel.", show_default=False),
    oor: Path = typer.Option(..., "--oor", help="Measured OOR file: angle (deg), deviation (µm); or order, "
                                                "amplitude (µm), phase (deg).", show_default=False),
    wheel: str = typer.Option(..., "--wheel", help=f"The measured wheel: {', '.join(WHEELS)}.",
                              show_default=False),
    distance_km: float = typer.Option(1.0, "--distance-km", min=0.0, help="Distance to predict over (km)."),
    limit_um: Optional[float] = typer.Option(None, "--limit-um", help="Amplitude limit (µm): print the distance "
                                                                       "at which the first order reaches it."),
    share: float = typer.Option(1.0, "--share", help="Fraction of the distance run in the store's condition, (0, 1]."),
    case: Optional[str] = typer.Option(None, "--case", help="Case id, when the store holds several cases."),
    figure: Optional[Path] = typer.Option(None, "--figure", help="Figure file (default: "
                                                                 "<store>/figures/predict_<wheel>.png)."),
    as_json: bool = typer.Option(False, "--json", help="Print the prediction as JSON instead of a table."),
) -> None:
    """Predict how the orders of a measured OOR grow, from a store's ETC.

    Each order of the measured spectrum grows as A(N) = A0 (1 + E)^N with E the ETC of that
    order on that wheel and N = share · D / (2π r) wheel revolutions. Prints a table
    (measured and predicted amplitude, growing orders marked), the distance at which the
    first order reaches --limit-um, and draws the measured vs predicted spectrum.
    """
    from tramwear_cli.excitation import OorFileError, read_oor_file
    from tramwear_cli.excitation.predict import e_folding_distance_m, predict as grow
    from tramwear_cli.study import aggregate
    from tramwear_cli.study.store import ResultStore, StoreError

    if wheel not in WHEELS:
        raise _fail(f"--wheel {wheel}: unknown wheel; allowed: {', '.join(WHEELS)}")
    if not 0.0 < share <= 1.0:
        raise _fail(f"--share {share:g}: must be a fraction in (0, 1]")
    if limit_um is not None and not limit_um > 0.0:
        raise _fail(f"--limit-um {limit_um:g}: must be > 0")
    try:
        spectrum = read_oor_file(oor)
    except OorFileError as exc:
        raise _fail(str(exc)) from None
    result_store = ResultStore(store)
    if not result_store.is_store():
        raise _fail(f"{store}: not a result store (no manifest.json); run `tramwear run` into it first")
    try:
        table = aggregate.etc_table(result_store, "none")
    except StoreError as exc:
        raise _fail(str(exc)) from None
    cases = list(dict.fromkeys(table["case_id"]))
    if case is None and len(cases) > 1:
        raise _fail(f"{store}: holds {len(cases)} cases ({', '.join(cases)}); choose one with --case")
    case_id = case if case is not None else (cases[0] if cases else "")
    rows = table[(table["case_id"] == case_id) & (table["wheel"] == wheel)]
    if rows.empty:
        have = sorted(set(table.loc[table["case_id"] == case_id, "wheel"]))
        if case_id not in cases:
            raise _fail(f"--case {case_id}: not in {store}; it holds {', '.join(cases) or 'no units'}")
        raise _fail(f"--wheel {wheel}: {store} has no ETC of that wheel (excited wheels: {', '.join(have)})")
    try:
        spectrum.check_orders(rows["order"], where=str(oor))
    except OorFileError as exc:
        raise _fail(str(exc)) from None
    try:
        result = grow(spectrum, rows, distance_km=distance_km, share=share,
                      limit_m=None if limit_um is None else limit_um * 1e-6)
    except ValueError as exc:
        raise _fail(f"{store}: wheel {wheel}: {exc}") from None

    case_rows = result_store.read_cases()
    case_json = case_rows.loc[case_rows["case_id"] == case_id, "case_json"]
    wear_map = json.loads(case_json.iloc[0])["contact"].get("wear_map", "jendel") if len(case_json) else "jendel"
    note = caveat(wear_map)
    out = result.table
    if as_json:
        typer.echo(json.dumps({
            "wheel": wheel,
            "distance_km": result.distance_km,
            "share": result.share,
            "case_id": case_id,
            "rolling_radius_m": result.rolling_radius_m,
            "revolutions": result.revolutions,
            "orders": [
                {"order": int(r.order), "initial_amplitude_m": float(r.initial_amplitude_m),
                 "evolution_tendency": _num(r.evolution_tendency), "predicted_amplitude_m": _num(r.predicted_amplitude_m),
                 "valid": bool(r.valid)}
                for r in out.itertuples()
            ],
            "orders_not_in_etc": result.orders_not_in_etc,
            "limit_m": result.limit_m,
            "distance_to_limit_km": result.distance_to_limit_km,
            "limiting_order": result.limiting_order,
            "caveat": note,
        }, indent=2))
    else:
        typer.echo(f"{store} case {case_id}, wheel {wheel}: {oor} over {distance_km:g} km "
                   f"(share {share:g}: {result.revolutions:.4g} revolutions of r = {result.rolling_radius_m:.4f} m)")
        shown = out.assign(
            A0_um=out["initial_amplitude_m"] * 1e6,
            A_um=out["predicted_amplitude_m"] * 1e6,
            trend=["not valid" if not v else ("grows" if e > 0 else "fades")
                   for v, e in zip(out["valid"], out["evolution_tendency"])],
        )[["order", "A0_um", "evolution_tendency", "A_um", "growth_factor", "trend"]].rename(
            columns={"evolution_tendency": "E", "growth_factor": "factor"})
        typer.echo(shown.to_string(index=False, formatters={
            "A0_um": "{:.3f}".format, "E": "{:+.3e}".format, "A_um": "{:.3f}".format, "factor": "{:.3g}".format}))
        growing = out[out["valid"] & (out["evolution_tendency"] > 0) & (out["initial_amplitude_m"] > 0)]
        growing = growing.sort_values("predicted_amplitude_m", ascending=False)
        if growing.empty:
            typer.echo("no measured order grows in this condition")
        else:
            top = growing.iloc[0]
            typer.echo("growing orders (largest predicted first): " + ", ".join(
                f"{int(r.order)} ({r.initial_amplitude_m * 1e6:.2f} -> {r.predicted_amplitude_m * 1e6:.3g} µm)"
                for r in growing.head(8).itertuples()) + (f", and {len(growing) - 8} more" if len(growing) > 8 else ""))
            typer.echo(f"fastest: order {int(growing.loc[growing['evolution_tendency'].idxmax(), 'order'])} grows "
                       f"by e in {e_folding_distance_m(float(growing['evolution_tendency'].max()), result.rolling_radius_m, share):.4g} m; "
                       f"largest after {distance_km:g} km: order {int(top.order)}")
        if limit_um is not None:
            if result.distance_to_limit_km is None:
                typer.echo(f"limit {limit_um:g} µm: not reached (no valid measured order grows)")
            elif result.distance_to_limit_km == 0.0:
                typer.echo(f"limit {limit_um:g} µm: already reached by order {result.limiting_order}")
            else:
                typer.echo(f"limit {limit_um:g} µm: reached by order {result.limiting_order} after "
                           f"{result.distance_to_limit_km:.4g} km")
        if result.orders_not_in_etc:
            typer.echo(f"orders of the file without an ETC in the store (no prediction): "
                       f"{format_orders(result.orders_not_in_etc)}")
        bad = out[~out["valid"]]
        if len(bad):
            typer.echo(f"orders whose ETC row is not valid (status not ok): "
                       + ", ".join(f"{int(r.order)} ({r.status})" for r in bad.itertuples()))
        typer.echo(f"note: {note}")

    from tramwear_cli.etc import save_figure
    from tramwear_cli.excitation.plot import plot_prediction

    path = figure if figure is not None else result_store.figures_dir / f"predict_{wheel}.png"
    fig = plot_prediction(out, distance_km=distance_km, limit_m=result.limit_m,
                          title=f"{result_store.root.name} {wheel}: {Path(oor).name}")
    (written,) = save_figure(fig, path)
    if not as_json:
        typer.echo(f"figure -> {written}")


def _num(value: float) -> float | None:
    return None if value is None or not math.isfinite(value) else float(value)


def evolve(
    scenario_file: Path = typer.Argument(..., help="Scenario YAML file with a single case.", show_default=False),
    oor: List[str] = typer.Option([], "--oor", metavar="WHEEL=FILE",
                                  help="OOR file of a wheel (replaces the scenario's excitation.oor_file for it)."),
    distance_km: float = typer.Option(..., "--distance-km", help="Total distance (km).", show_default=False),
    steps: int = typer.Option(..., "--steps", min=1, max=100_000, help="Number of steps (each D/N km).",
                              show_default=False),
    out: Optional[Path] = typer.Option(None, "--out", help="Output folder (default: results/<scenario name>-evolve)."),
    orders: Optional[str] = typer.Option(None, "--orders", metavar="SPEC",
                                         help="Orders kept in the OOR (default: the scenario's excitation.orders)."),
    set_: List[str] = typer.Option([], "--set", metavar="KEY=VALUE", help="Override a base key, as in `run`."),
    resume: bool = typer.Option(True, "--resume/--fresh", help="Continue the folder's evolution, or start anew."),
) -> None:
    """Closed-loop wear: simulate with the current OOR, remove one step's wear from it, repeat.

    The OOR of each wheel comes from the scenario's excitation.oor_file or --oor
    (e.g. --oor front_inner=wheel.csv). Each of the N steps simulates the scenario's case
    with the current OOR on the wheels, takes each wheel's wear per revolution minus its
    mean, scales it by the revolutions of D/N km and subtracts it from the OOR (on the kept
    orders). Writes evolution.parquet (step, distance_km, wheel, order, amplitude_m,
    phase_deg) and a figure of the order amplitudes over distance; re-running resumes after
    the last complete step. Exit code 1 if a step fails, 2 on user errors, 130 if interrupted.
    """
    from tramwear_cli.evolve import simulate
    from tramwear_cli.evolve.loop import EvolutionFailure
    from tramwear_cli.evolve.run import EvolveFolder, EvolveInputs, run_evolution
    from tramwear_cli.excitation import OorFileError, read_oor_file
    from tramwear_cli.scenario import ScenarioError, load_scenario, parse_orders
    from tramwear_cli.study.runner import RESULTS_DIR
    from tramwear_cli.study.store import StoreError
    from tramwear_cli.units import work

    if not distance_km > 0.0:
        raise _fail(f"--distance-km {distance_km:g}: must be > 0")
    overrides = list(set_)
    if orders is not None:
        try:
            parse_orders(orders)
        except ValueError as exc:
            raise _fail(f"--orders {orders}: {exc}") from None
        overrides.append(f"excitation.orders={orders}")
    try:
        scenario = load_scenario(scenario_file, overrides)
    except ScenarioError as exc:
        raise _fail(str(exc)) from None
    cases = scenario.cases()
    if len(cases) != 1:
        raise _fail(f"{scenario_file}: evolve runs one case, the scenario has {len(cases)}; pin the swept keys "
                    f"with --set (e.g. --set {next(iter(scenario.sweep))}=...)")
    case = cases[0]
    files = {w: Path(f) for w, f in case.to_dict()["excitation"]["oor_file"].items()}
    labels = {w: f"{scenario_file}: excitation.oor_file.{w}" for w in files}
    for text in oor:
        wheel, sep, name = text.partition("=")
        if not sep or wheel not in WHEELS or not name:
            raise _fail(f"--oor {text}: expected WHEEL=FILE with WHEEL one of {', '.join(WHEELS)}")
        files[wheel] = Path(name).expanduser().resolve()
        labels[wheel] = f"--oor {text}"
    if not files:
        raise _fail(f"{scenario_file}: no OOR to evolve: give excitation.oor_file in the scenario or --oor WHEEL=FILE")
    kept = case.orders
    spectra = {}
    for wheel, path in files.items():
        try:
            spectra[wheel] = read_oor_file(path)
            spectra[wheel].check_orders(kept)
        except OorFileError as exc:
            raise _fail(f"{labels[wheel]}: {exc}") from None
    inputs = EvolveInputs(case=case, spectra=spectra, files=files, orders=kept, distance_km=distance_km, steps=steps)
    folder = EvolveFolder(out if out is not None else RESULTS_DIR / f"{scenario.name}-evolve")
    try:
        table = run_evolution(inputs, folder, settle=work.settle_case, load_settled=work.SettledState.load,
                              make_simulate=simulate.spectrum_simulator, fresh=not resume,
                              command=["tramwear", *sys.argv[1:]], report=typer.echo)
    except StoreError as exc:
        raise _fail(str(exc)) from None
    except (EvolutionFailure, work.SimulationFailure) as exc:
        raise _fail(f"{folder.root}: {exc}; the steps before it are kept", code=EXIT_FAILED_UNITS) from None
    except KeyboardInterrupt:
        typer.echo(f"interrupted: {folder.table_path} holds the complete steps; run the same command again to "
                   "continue", err=True)
        raise typer.Exit(code=EXIT_INTERRUPTED) from None

    from tramwear_cli.etc import save_figure
    from tramwear_cli.excitation.plot import plot_evolution

    shown = table[table["wheel"].isin(list(files))]
    (written,) = save_figure(plot_evolution(shown, title=scenario.name), folder.figure_path)
    last = shown[shown["step"] == shown["step"].max()]
    first = shown[shown["step"] == 0].set_index(["wheel", "order"])["amplitude_m"]
    typer.echo(f"{folder.root}: {int(shown['step'].max())} steps, {float(last['distance_km'].iloc[0]):g} km -> "
               f"{folder.table_path}; figure -> {written}")
    for wheel, rows in last.groupby("wheel", sort=False):
        top = rows.sort_values("amplitude_m", ascending=False).head(5)
        typer.echo(f"  {wheel}: " + ", ".join(
            f"order {int(r.order)} {first[(wheel, r.order)] * 1e6:.3g} -> {r.amplitude_m * 1e6:.3g} µm"
            for r in top.itertuples()))


def register(app: typer.Typer) -> None:
    add_command(app, "predict", predict)
    add_command(app, "evolve", evolve)
