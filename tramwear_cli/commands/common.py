"""What every command module shares: the user-error exit code, the help-text rule, and
opening a result store's ETC for the commands that read one (``predict``, ``calibrate``)."""

from __future__ import annotations

import inspect
from pathlib import Path
from typing import Callable, NoReturn, Sequence

import typer

EXIT_USER_ERROR = 2
"""Exit code of a user error (bad file, key, value or option): one message, no traceback."""

CACHE_FOLDER_HELP = ("The case cache folder (default: $TRAMWEAR_CACHE, else $XDG_CACHE_HOME/tramwear or "
                     "~/.cache/tramwear; TRAMWEAR_CACHE=off turns it off).")
"""Help of the ``--cache DIR`` option of the commands that use the case cache (``run``, ``cache``)."""


def help_text(doc: str | None) -> str:
    """A docstring as help text: paragraphs kept, the lines of each joined (typer would keep
    the docstring's hard line breaks in the middle of sentences)."""
    paragraphs = inspect.cleandoc(doc or "").split("\n\n")
    return "\n\n".join(" ".join(line.strip() for line in p.splitlines()) for p in paragraphs)


def add_command(app: typer.Typer, name: str, function: Callable) -> None:
    """Register ``function`` as command ``name`` with its docstring as help text."""
    app.command(name, help=help_text(function.__doc__))(function)


def user_error(message: str) -> NoReturn:
    """Print ``error: message`` on stderr and leave with the user-error exit code."""
    typer.echo(f"error: {message}", err=True)
    raise typer.Exit(code=EXIT_USER_ERROR)


def store_etc_table(store: Path):
    """``(ResultStore, its ETC table, E un-normalised)`` of an existing result store; a folder
    that is not a store, or one that cannot be read, is a user error."""
    from tramwear_cli.study import aggregate
    from tramwear_cli.study.store import ResultStore, StoreError

    result_store = ResultStore(store)
    if not result_store.is_store():
        user_error(f"{store}: not a result store (no manifest.json); run `tramwear run` into it first")
    try:
        return result_store, aggregate.etc_table(result_store, "none")
    except StoreError as exc:
        user_error(str(exc))


def chosen_case(store: Path, cases: Sequence[str], case: str | None) -> str:
    """The case ``--case`` names, or the store's only case (a store of several needs ``--case``)."""
    if case is None and len(cases) > 1:
        user_error(f"{store}: holds {len(cases)} cases ({', '.join(cases)}); choose one with --case")
    return case if case is not None else (cases[0] if cases else "")
