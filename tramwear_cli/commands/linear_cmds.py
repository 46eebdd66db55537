"""``tramwear frf``: the wear frequency response of the linearised model per case.

User errors (bad file, key or value) print one message on stderr and exit with code 2.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import List, Optional

import typer

from tramwear_cli.commands.common import add_command, user_error
from tramwear_cli.wheels import WHEELS


def frf(
    file: Path = typer.Argument(..., help="Scenario YAML file.", show_default=False),
    wheel: str = typer.Option("front_inner", "--wheel", help=f"Excited wheel: one of {', '.join(WHEELS)}."),
    fmin: float = typer.Option(1.0, "--fmin", min=0.01, help="Lowest frequency (Hz)."),
    fmax: float = typer.Option(150.0, "--fmax", min=0.01, help="Highest frequency (Hz)."),
    df: float = typer.Option(0.1, "--df", min=1e-4, help="Frequency step (Hz)."),
    out: Optional[Path] = typer.Option(None, "--out", help="Folder for the tables (Parquet) and figures "
                                       "(default: results/<scenario name>-frf)."),
    json_: bool = typer.Option(False, "--json", help="Print the response table as JSON instead of a summary."),
    set_: List[str] = typer.Option([], "--set", metavar="KEY=VALUE", help="Override a base key as `run` would."),
) -> None:
    """Wear frequency response of each case, linearised at its settled curving state.

    For OOR on the excited wheel: amplitude and phase per µm of OOR of every patch's normal
    force, creepages, spin, wear depth and wear angle, of the axle bridges' modal
    coordinates, and E(f), on a fine frequency grid; written as `<case_id>-<wheel>.parquet`
    and a figure per case (docs/linear.md).
    """
    import numpy as np

    from tramwear_cli.scenario import ScenarioError, load_scenario

    if wheel not in WHEELS:
        user_error(f"--wheel: unknown wheel {wheel!r}; allowed: {', '.join(WHEELS)}")
    if fmax <= fmin:
        user_error(f"--fmax ({fmax:g} Hz) must be above --fmin ({fmin:g} Hz)")
    try:
        scenario = load_scenario(file, set_)
    except ScenarioError as exc:
        user_error(str(exc))
    from tramwear_cli.linear.frf import frf_table, plot_frf
    from tramwear_cli.linear.jacobian import PatchMismatch, linearise_state
    from tramwear_cli.simulation.setup import kernel_inputs
    from tramwear_cli.units.settle import SimulationFailure, steady_curving_state

    folder = out if out is not None else Path("results") / f"{scenario.name}-frf"
    folder.mkdir(parents=True, exist_ok=True)
    freqs = np.arange(fmin, fmax + 0.5 * df, df)
    tables = []
    failed = 0
    for case in scenario.cases():
        try:
            inputs = kernel_inputs(case.to_dict())
            q, v, _ = steady_curving_state(inputs)
            lin = linearise_state(inputs, q, v)
        except (SimulationFailure, PatchMismatch) as exc:
            typer.echo(f"case {case.case_id}: {exc}", err=True)
            failed += 1
            continue
        table = frf_table(lin, WHEELS.index(wheel), freqs, inputs)
        table.insert(0, "case_id", case.case_id)
        path = folder / f"{case.case_id}-{wheel}.parquet"
        table.to_parquet(path, index=False)
        fig = plot_frf(table, wheel, title=f"{scenario.name} {case.case_id} {case.label() if case.parameters else ''}: "
                                          f"OOR on the {wheel.replace('_', ' ')} wheel")
        fig.savefig(path.with_suffix(".png"), dpi=200)
        tables.append(table)
        if not json_:
            e = table["evolution_tendency"].to_numpy()
            k = int(np.argmax(e))
            typer.echo(f"case {case.case_id}: {len(table)} frequencies {fmin:g}-{fmax:g} Hz; largest E "
                       f"{e[k]:.3e} at {table['frequency_hz'].iloc[k]:.1f} Hz (order {table['order'].iloc[k]:.2f}) "
                       f"-> {path}, {path.with_suffix('.png')}")
    if json_:
        typer.echo(json.dumps([t.to_dict(orient="list") for t in tables]))
    if failed:
        raise typer.Exit(code=1)


def register(app: typer.Typer) -> None:
    add_command(app, "frf", frf)
