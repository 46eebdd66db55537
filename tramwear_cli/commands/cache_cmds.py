"""Command ``cache``: where the case cache is, what it holds, and deleting it."""

from __future__ import annotations

from pathlib import Path
from typing import Optional

import typer

from tramwear_cli.commands.common import CACHE_FOLDER_HELP, add_command, user_error


def cache(
    clear: bool = typer.Option(False, "--clear", help="Delete the whole case cache (every code version)."),
    prune: bool = typer.Option(False, "--prune", help="Delete the entries of the other code versions (kept "
                                                      "until now, never used again by this code)."),
    directory: Optional[Path] = typer.Option(None, "--cache", metavar="DIR", help=CACHE_FOLDER_HELP),
) -> None:
    """Show the case cache that `tramwear run` shares between result stores: its folder, and
    per code version (a hash of tramwear's sources and the numpy, scipy and numba versions)
    the settled cases, units and bytes it holds. Any change of the code starts a new version;
    --prune deletes the others, --clear the whole cache."""
    from tramwear_cli.study.cache import CacheError, code_version, configured_dir, versions_in
    from tramwear_cli.study.cache import clear as clear_cache
    from tramwear_cli.study.executor import work_module_name

    if clear and prune:
        user_error("--clear and --prune: choose one (--clear deletes every version)")
    root, source = configured_dir(directory)
    if root is None:
        if clear or prune:
            user_error(f"the case cache is off ({source}); name the folder to delete with --cache DIR")
        typer.echo(f"case cache: off ({source})")
        return
    current = code_version(work_module_name())
    if clear or prune:
        try:
            freed = clear_cache(root, keep=current if prune else None)
        except CacheError as exc:
            user_error(str(exc))
        typer.echo(f"{root}: deleted {'the other code versions' if prune else 'the case cache'}, "
                   f"{_size(freed)} freed")
        return
    versions = versions_in(root)
    typer.echo(f"case cache: {root} ({source}); this code's version {current}")
    if not versions:
        typer.echo("  empty")
    for v in versions:
        mark = "this code" if v["code_version"] == current else "other code"
        typer.echo(f"  {v['code_version']}  {mark:10s}  {v['settled']} settled case(s), {v['units']} unit(s), "
                   f"{_size(v['bytes'])}" + (f", since {v['created_utc']}" if v["created_utc"] else ""))


def _size(n: int) -> str:
    for unit in ("B", "kB", "MB", "GB"):
        if n < 1000 or unit == "GB":
            return f"{n:.0f} {unit}" if unit == "B" else f"{n:.1f} {unit}"
        n /= 1000
    return f"{n:.1f} GB"


def register(app: typer.Typer) -> None:
    add_command(app, "cache", cache)
