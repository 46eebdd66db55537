"""Command ``report``: result stores in, a self-contained HTML report and a Markdown summary out.

User errors (not a store, a bad --compare group) print one message on stderr and exit with
code 2.
"""

from __future__ import annotations

from pathlib import Path
from typing import List, Optional

import typer

from tramwear_cli.commands.common import EXIT_USER_ERROR, help_text


def report(
    results: List[Path] = typer.Argument(..., metavar="STORE", help="Result stores, or folders holding several.",
                                        show_default=False),
    out: Optional[Path] = typer.Option(None, "--out", help="Report folder (default: results/report)."),
    compare: List[str] = typer.Option([], "--compare", metavar="NAME,NAME",
                                      help="Scenario names to draw together in one jointly normalised figure, "
                                           "e.g. radius,radius_straight (repeatable)."),
    title: str = typer.Option("tramwear report", "--title", help="Title of the report."),
    calibration: Optional[Path] = typer.Option(None, "--calibration", metavar="FILE",
                                               help="Wear-rate calibration (from `tramwear calibrate`): rates per km; "
                                                    "without it they are uncalibrated (per model km)."),
) -> None:
    """Write report.html (self-contained: figures embedded, no network) and report.md (with
    figures/*.png) from result stores.

    Per study: the cases and the run's status, the ETC figure of the sweep with joint
    normalisation, the distinctive growing orders per wheel (frequency, order, wavelength,
    E un-normalised and normalised) with the natural modes of the model near each peak, the
    contact situation of each case (patches per wheel, where on the profile), the speed x
    order heat map for a speed sweep and, for a solid axle with both wheels of a wheelset
    excited, the ETC including the coupled wheel's OOR. Rates (mean wear, growth in dB per
    km) are uncalibrated (per model km) unless --calibration gives the wear-rate factor.
    """
    from tramwear_cli.excitation.calibration import CalibrationError, read_calibration
    from tramwear_cli.report import DEFAULT_OUT, build_report
    from tramwear_cli.study.store import StoreError

    cal = None
    if calibration is not None:
        try:
            cal = read_calibration(calibration)
        except CalibrationError as exc:
            typer.echo(f"error: --calibration {exc}", err=True)
            raise typer.Exit(code=EXIT_USER_ERROR)

    groups = [[name.strip() for name in text.split(",") if name.strip()] for text in compare]
    bad = [text for text, group in zip(compare, groups) if len(group) < 2]
    if bad:
        typer.echo(f"error: --compare {bad[0]}: give at least two scenario names separated by commas", err=True)
        raise typer.Exit(code=EXIT_USER_ERROR)
    try:
        result = build_report(results, out if out is not None else DEFAULT_OUT, compare=groups, title=title,
                              calibration=cal)
    except (StoreError, ValueError) as exc:
        typer.echo(f"error: {exc}", err=True)
        raise typer.Exit(code=EXIT_USER_ERROR)
    for warning in result.warnings:
        typer.echo(f"warning: {warning}", err=True)
    typer.echo(f"report of {', '.join(result.studies)}: {result.html_path} and {result.markdown_path} "
               f"({len(result.figures)} figure{'' if len(result.figures) == 1 else 's'})")


def register(app: typer.Typer) -> None:
    app.command("report", help=help_text(report.__doc__))(report)
