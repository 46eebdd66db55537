"""The ``tramwear`` command line.

Each command group lives in its own module under ``tramwear_cli.commands`` and exposes
``register(app)``; this file only joins them, so a command module can be added without
touching the others.
"""

from __future__ import annotations

import importlib

import typer

app = typer.Typer(
    name="tramwear",
    help=(
        "Predict which out-of-round (OOR) orders of tram wheels grow into polygonal "
        "wheels: simulate scenario sweeps and reduce them to evolution tendency curves."
    ),
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
)

# Command modules, in the order their commands appear in --help.
_COMMAND_MODULES = (
    "tramwear_cli.commands.run_cmds",      # run, etc, validate
    "tramwear_cli.commands.model_cmds",    # modes, contact
    "tramwear_cli.commands.contact_cmds",  # creep, profiles
    "tramwear_cli.commands.report_cmds",   # report
)

for _name in _COMMAND_MODULES:
    try:
        _module = importlib.import_module(_name)
    except ModuleNotFoundError as exc:  # a command group not written yet
        if exc.name != _name:
            raise
        continue
    _module.register(app)


def main() -> None:  # pragma: no cover - console entry point
    app()


if __name__ == "__main__":  # pragma: no cover
    main()
