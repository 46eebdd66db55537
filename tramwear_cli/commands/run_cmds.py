"""Commands ``run``, ``etc`` and ``validate``: scenario files in, result stores and ETCs out.

User errors (bad file, key or value, missing file, locked store) print one message on
stderr and exit with code 2. ``run`` exits 1 when units failed and 130 when interrupted.
"""

from __future__ import annotations

import sys
from concurrent.futures.process import BrokenProcessPool
from enum import Enum
from pathlib import Path
from typing import List, Optional

import typer

from tramwear_cli.commands.common import CACHE_FOLDER_HELP, EXIT_USER_ERROR, help_text
from tramwear_cli.scenario import ScenarioError, format_orders, load_scenario, parse_orders
from tramwear_cli.wheels import WHEELS
from tramwear_cli.study.executor import DEFAULT_JOBS

EXIT_FAILED_UNITS = 1
EXIT_INTERRUPTED = 130


class Normalize(str, Enum):
    curve = "curve"
    joint = "joint"
    none = "none"


class XAxis(str, Enum):
    frequency = "frequency"
    order = "order"


class FigureFormat(str, Enum):
    png = "png"
    pdf = "pdf"
    svg = "svg"


def lateral_acceleration_warnings(cases) -> list[str]:
    """A warning per case whose uncompensated lateral acceleration is beyond what a tram runs
    (``track.speed.HIGH_LATERAL_ACCELERATION_MPS2``): such a case may end in flange climb or
    loss of contact rather than in an ETC."""
    from tramwear_cli.track.speed import HIGH_LATERAL_ACCELERATION_MPS2, lateral_acceleration_mps2

    lines = []
    for case in cases:
        track = case.to_dict()["track"]
        a = lateral_acceleration_mps2(case.speed_mps, track["curve_radius_m"], float(track["cant_mm"]))
        if abs(a) > HIGH_LATERAL_ACCELERATION_MPS2:
            lines.append(f"warning: case {case.case_id} ({case.label() if case.parameters else 'base'}): "
                         f"{case.speed_mps * 3.6:.1f} km/h on R = {track['curve_radius_m']:g} m gives {a:.2f} m/s² "
                         f"uncompensated lateral acceleration (trams run about 1 m/s² at most); "
                         f"it may end in flange climb or loss of contact")
    return lines


def _fail(message: str, code: int = EXIT_USER_ERROR) -> typer.Exit:
    typer.echo(f"error: {message}", err=True)
    return typer.Exit(code=code)


def validate(
    files: List[Path] = typer.Argument(..., metavar="FILE", help="Scenario YAML files to check.", show_default=False),
    set_: List[str] = typer.Option([], "--set", metavar="KEY=VALUE",
                                   help="Override a base key as `run` would, e.g. vehicle.axle_stiffness_factor=1.5."),
    sweep: List[str] = typer.Option([], "--sweep", metavar="KEY=V1,V2",
                                    help="Sweep a base key over these values (with other --sweep keys and the "
                                         "file's sweep: every combination), e.g. operation.speed_kmh=15,20,25."),
) -> None:
    """Check scenario files and print their expanded cases (ids, swept values, speed, units).

    Errors name the file, the key path, the bad value and what is allowed; exit code 2.
    """
    bad = 0
    for path in files:
        try:
            scenario = load_scenario(path, set_, sweep)
        except ScenarioError as exc:
            typer.echo(f"error: {exc}", err=True)
            bad += 1
            continue
        cases = scenario.cases()
        units = sum(len(c.wheels) * len(c.orders) for c in cases)
        typer.echo(f"{path}: ok - scenario {scenario.name!r}, {len(cases)} case(s), {units} work unit(s)")
        for case in cases:
            d = case.to_dict()
            radius = d["track"]["curve_radius_m"]
            track = "straight" if radius is None else f"R = {radius:g} m"
            typer.echo(
                f"  {case.case_id}  {case.label() if case.parameters else '(base)'}: {track}, "
                f"v = {case.speed_mps * 3.6:.1f} km/h, {d['vehicle']['flexibility']}/{d['vehicle']['wheelset']}, "
                f"friction {d['contact']['friction']}, orders {format_orders(case.orders)}, wheels {','.join(case.wheels)}"
            )
        for line in lateral_acceleration_warnings(cases):
            typer.echo(line, err=True)
    if bad:
        raise typer.Exit(code=EXIT_USER_ERROR)


class Executor(str, Enum):
    local = "local"
    dask = "dask"


def run(
    file: Path = typer.Argument(..., help="Scenario YAML file.", show_default=False),
    out: Optional[Path] = typer.Option(None, "--out", help="Result store folder (default: results/<scenario name>, "
                                       "with the --set overrides and --sweep keys appended to the name)."),
    jobs: int = typer.Option(DEFAULT_JOBS, "--jobs", "-j", min=1, max=256,
                             help="Worker processes (one numba thread each); with --executor dask and no "
                                  "--scheduler, the workers of the local Dask cluster."),
    orders: Optional[str] = typer.Option(None, "--orders", metavar="SPEC",
                                         help="Run only these orders, e.g. 1-12 or 1-5,9 (the study keeps its plan)."),
    wheels: Optional[str] = typer.Option(None, "--wheels", metavar="LIST",
                                         help=f"Run only these excited wheels, comma-separated: {','.join(WHEELS)}."),
    set_: List[str] = typer.Option([], "--set", metavar="KEY=VALUE",
                                   help="Override a base key (validated like the file); setting a swept key pins it."),
    sweep: List[str] = typer.Option([], "--sweep", metavar="KEY=V1,V2",
                                    help="Sweep a base key over these values (with other --sweep keys and the "
                                         "file's sweep: every combination), e.g. operation.speed_kmh=15,20,25."),
    resume: bool = typer.Option(True, "--resume/--fresh",
                                help="Skip units already in the store, or delete the store's results first."),
    retry_failed: bool = typer.Option(False, "--retry-failed", help="Run again the units recorded as failed."),
    executor: Executor = typer.Option(Executor.local, "--executor",
                                      help="local worker processes, or a Dask cluster (needs the [dask] extra)."),
    scheduler: Optional[str] = typer.Option(None, "--scheduler", metavar="ADDRESS",
                                            help="With --executor dask: the scheduler of a running cluster, e.g. "
                                                 "tcp://host:8786 (default: start a local cluster of --jobs workers)."),
    dry_run: bool = typer.Option(False, "--dry-run", help="Print the cases, the units to run and already in the "
                                                          "store, and an estimated wall time; run nothing."),
    no_cache: bool = typer.Option(False, "--no-cache", help="Neither read nor write the case cache (the settled "
                                                            "states and units that all result stores share)."),
    cache: Optional[Path] = typer.Option(None, "--cache", metavar="DIR", help=CACHE_FOLDER_HELP),
) -> None:
    """Simulate every work unit (case x excited wheel x order) of a scenario into a result store.

    Runs on --jobs worker processes (or a Dask cluster), shows progress (units done, failed,
    ETA), and writes the store: scenario.yaml, manifest.json, cases.parquet and one Parquet
    file per unit, each written atomically. The store is the study: --orders and --wheels
    only choose which of its units run. Re-running resumes; a second run on the same store
    is refused while one is running. Settled cases and units computed before by any store
    (same case id, same code version) are copied from the case cache instead of computed.
    Exit code 1 if units failed, 2 on user errors, 130 if interrupted.
    """
    from tramwear_cli.study.backends import DaskUnavailable
    from tramwear_cli.study.executor import WorkUnavailable
    from tramwear_cli.study.progress import make_progress
    from tramwear_cli.study.runner import default_store_dir, execute_run
    from tramwear_cli.study.store import ResultStore, StoreError

    selected_orders = None
    if orders is not None:
        try:
            selected_orders = parse_orders(orders)
        except ValueError as exc:
            raise _fail(f"--orders {orders}: {exc}") from None
    selected_wheels = None
    if wheels is not None:
        selected_wheels = [w.strip() for w in wheels.split(",") if w.strip()]
        unknown = [w for w in selected_wheels if w not in WHEELS]
        if unknown or not selected_wheels:
            raise _fail(f"--wheels {wheels}: unknown wheel {', '.join(unknown) or '(none given)'}; "
                        f"allowed: {', '.join(WHEELS)}")
    if scheduler is not None and executor != Executor.dask:
        raise _fail(f"--scheduler {scheduler}: only used with --executor dask")
    if no_cache and cache is not None:
        raise _fail(f"--cache {cache} and --no-cache: choose one")
    try:
        scenario = load_scenario(file, set_, sweep)
    except ScenarioError as exc:
        raise _fail(str(exc)) from None
    for line in lateral_acceleration_warnings(scenario.cases()):
        typer.echo(line, err=True)
    store = ResultStore(out if out is not None else default_store_dir(scenario, [*set_, *sweep]))
    if dry_run:
        from tramwear_cli.study.cache import CaseCache, configured_dir
        from tramwear_cli.study.executor import work_module_name
        from tramwear_cli.study.preview import dry_run_lines

        if store.root.exists() and not store.root.is_dir():
            raise _fail(f"{store.root}: is a file, not a folder; --out must name a result store folder")
        cache_root, _ = configured_dir(cache, not no_cache)
        cache_view = CaseCache(cache_root, work_module_name()) if cache_root is not None else None
        for line in dry_run_lines(scenario, store, orders=selected_orders, wheels=selected_wheels,
                                  retry_failed=retry_failed, fresh=not resume, workers=jobs, cache=cache_view):
            typer.echo(line)
        return
    try:
        summary = execute_run(scenario, store, jobs=jobs, fresh=not resume, retry_failed=retry_failed,
                              set_overrides=set_, command=["tramwear", *sys.argv[1:]], progress=make_progress(),
                              orders=selected_orders, wheels=selected_wheels, executor=executor.value,
                              scheduler=scheduler, cache_dir=cache, use_cache=not no_cache)
    except (StoreError, DaskUnavailable) as exc:
        raise _fail(str(exc)) from None
    except WorkUnavailable as exc:
        raise _fail(str(exc), code=EXIT_FAILED_UNITS) from None
    except BrokenProcessPool:
        raise _fail(f"a worker process died (out of memory, or a crash in compiled code); {store.root} keeps "
                    "the complete units: run the same command again to resume, or with --jobs 1 to see "
                    "the crash", code=EXIT_FAILED_UNITS) from None

    counts = (store.read_manifest() or {}).get("units", summary.counts)
    outside = counts.get("outside_plan", 0)
    typer.echo(
        f"{scenario.name}: {counts['total']} units: {counts['ok']} ok, "
        + (f"{counts['nonlinear']} nonlinear (not valid for the ETC), " if counts.get("nonlinear") else "")
        + f"{counts['failed']} failed, "
        f"{counts['pending']} pending{f' (+{outside} outside the plan)' if outside else ''} "
        f"(this run: {summary.total_units} selected, {len(summary.outcomes)} run, "
        + (f"{summary.cached_units} from cache, " if summary.cached_units else "")
        + f"{summary.skipped_units} skipped) "
        f"in {summary.wall_time_s:.1f} s -> {store.root}"
    )
    for outcome in summary.failed[:10]:
        first = outcome.reason.splitlines()[0] if outcome.reason else ""
        typer.echo(f"  failed: case {outcome.key.case_id} {outcome.key.excited_wheel} order {outcome.key.order}: {first}",
                   err=True)
    if len(summary.failed) > 10:
        typer.echo(f"  ... and {len(summary.failed) - 10} more failed units (see the unit files' reason column)", err=True)
    if summary.interrupted:
        typer.echo("interrupted: the store holds only complete units; run the same command again to finish", err=True)
        raise typer.Exit(code=EXIT_INTERRUPTED)
    if summary.failed or summary.counts["failed"]:
        raise typer.Exit(code=EXIT_FAILED_UNITS)


def etc(
    results: List[Path] = typer.Argument(..., metavar="STORE", help="Result stores, or folders holding several.",
                                        show_default=False),
    out: Optional[Path] = typer.Option(None, "--out", help="Folder for the figures (default: <store>/figures)."),
    normalize: Normalize = typer.Option(Normalize.joint, "--normalize",
                                        help="Scale E so that the largest |E| of a figure's curves is 1 (joint: "
                                             "the curves compare), the largest of each curve (shapes only), or "
                                             "not at all. etc.parquet records it (etc_normalization) and keeps E."),
    x: XAxis = typer.Option(XAxis.frequency, "--x", help="Bottom axis of the figures; the other one is on top "
                                                         "(one per curve where the curves' f/order differ)."),
    csv: bool = typer.Option(False, "--csv", help="Also write etc.csv and unit_stats.csv (contact statistics and "
                                                  "diagnostics per unit and wheel) into each store."),
    fmt: FigureFormat = typer.Option(FigureFormat.png, "--format", help="Figure file format."),
    top: int = typer.Option(3, "--top", min=1, max=50, help="Dominant growing orders to print per curve."),
) -> None:
    """Reduce result stores to evolution tendency curves (ETCs).

    Writes etc.parquet into each store, draws one figure per store (the curves of a sweep
    together, the title naming the case, the legend what differs and each curve's max|E|)
    and prints the dominant growing orders per wheel (order, frequency, E).
    """
    from tramwear_cli.study import aggregate
    from tramwear_cli.study.preview import incompleteness, scenario_change
    from tramwear_cli.study.store import StoreError

    try:
        stores = aggregate.find_stores(results)
    except StoreError as exc:
        raise _fail(str(exc)) from None
    for store in stores:
        try:
            table = aggregate.etc_table(store, normalize.value)
        except StoreError as exc:
            raise _fail(str(exc)) from None
        aggregate.write_etc_table(store, table)
        if csv:
            from tramwear_cli.study.export import write_csv_tables

            typer.echo(f"{store.root}: CSV -> {', '.join(str(p) for p in write_csv_tables(store, table))}")
        cases = store.read_cases()
        parameters = aggregate.parameter_columns(cases)
        ok = int((table["status"] == "ok").sum())
        nonlinear = int((table["status"] == "nonlinear").sum())
        typer.echo(f"{store.root}: {len(table)} ETC rows ({ok} ok"
                   + (f", {nonlinear} nonlinear: not valid for the ETC, left out of the curves" if nonlinear else "")
                   + f") -> {store.etc_path}")
        if ok == 0:
            typer.echo(f"{store.root}: no successful units; no figure drawn", err=True)
            continue
        scenario = str(table["scenario"].iloc[0])
        missing = incompleteness(store)   # a part of the plan has not run or failed: say so everywhere
        if missing:
            typer.echo(f"warning: {store.root}: the study is incomplete ({missing}); its curves have gaps "
                       f"(`tramwear status {store.root}` says what a resume would run)", err=True)
        changed = scenario_change(store)   # the curves are of the scenario as it was run: say so everywhere
        if changed:
            typer.echo(f"warning: {store.root}: {changed}; the curves are those of the earlier plan "
                       f"(`tramwear run` of the file into this store brings it up to date)", err=True)
        caveats = [text for text, applies in ((f"incomplete: {missing}", missing),
                                              ("scenario changed since the run", changed)) if applies]
        figure = (out if out is not None else store.figures_dir) / f"{store.root.name}_etc.{fmt.value}"
        aggregate.draw_etc(table, normalize=normalize.value, title=scenario + (f" ({'; '.join(caveats)})" if caveats else ""),
                           path=figure, parameters=parameters,
                           cases=cases, x="order" if x == XAxis.order else "frequency_hz", store=store)
        typer.echo(f"{store.root}: figure -> {figure}")
        peaks = aggregate.dominant_orders(table, parameters, top=top)
        if peaks.empty:
            typer.echo(f"{scenario}: no growing orders (E > 0) found")
            continue
        typer.echo(f"{scenario}: dominant growing orders (E per revolution, un-normalised)"
                   + (f" of an incomplete study ({missing})" if missing else "")
                   + (" of the scenario as it was run (it changed since)" if changed else ""))
        # the physical case first, the hash last
        shown = peaks.drop(columns=["scenario"]).rename(columns={"evolution_tendency": "E"})
        shown = shown[[c for c in shown.columns if c != "case_id"] + ["case_id"]]
        typer.echo(shown.to_string(index=False, formatters={"frequency_hz": "{:.1f}".format, "E": "{:.3e}".format,
                                                            "wavelength_mm": "{:.0f}".format}))
        edge = peaks[peaks["at_edge"]]
        if len(edge):
            orders = ", ".join(sorted({str(o) for o in edge["order"]}, key=int))
            typer.echo(f"{scenario}: a peak at the edge of the orders run (order {orders}): the curve may still "
                       f"rise beyond it; run the neighbouring orders (--set excitation.orders=...) to find its top")


def register(app: typer.Typer) -> None:
    for name, command in (("run", run), ("etc", etc), ("validate", validate)):
        app.command(name, help=help_text(command.__doc__))(command)
