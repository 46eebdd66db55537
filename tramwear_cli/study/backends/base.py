"""What every backend is: the interface, and the Dask check that needs no Dask.

A backend submits a function call and returns a future (``concurrent.futures`` style:
``done()``, ``result()``, ``exception()``); ``wait_first`` waits until one of several
futures has finished. Tasks receive their inputs by value (the settled states are small).
"""

from __future__ import annotations

import importlib.util
from concurrent.futures import Future
from typing import Callable

EXECUTORS = ("local", "dask")

INSTALL_HINT = 'pip install -e ".[dask]"'


class DaskUnavailable(RuntimeError):
    """``--executor dask`` without the optional packages, or no cluster at the address."""


def check_dask() -> None:
    """Raise ``DaskUnavailable`` (with the install command) if dask or distributed is missing."""
    missing = [name for name in ("dask", "distributed") if importlib.util.find_spec(name) is None]
    if missing:
        raise DaskUnavailable(
            f"--executor dask needs the optional packages dask and distributed ({', '.join(missing)} not "
            f"installed); install them with: {INSTALL_HINT}"
        )


def call_here(fn: Callable, *args) -> Future:
    """``fn(*args)`` in this process, as a finished future (its exception kept like a worker's)."""
    future: Future = Future()
    try:
        future.set_result(fn(*args))
    except Exception as exc:  # noqa: BLE001 - delivered to the caller through the future
        future.set_exception(exc)
    return future


class Backend:
    """The interface; ``window`` is how many tasks to keep queued (about two per worker)."""

    name = "local"
    scheduler: str | None = None
    window = 1
    settles_in_parent = False
    """Whether this process settles the first case itself while the workers start."""
    baseline_in_parent = False
    """Whether it then runs that case's baseline too (the workers must not run dry meanwhile:
    tasks queued ahead of them, ``window`` > workers)."""

    def submit(self, fn: Callable, *args, label: str = "") -> Future: ...

    def wait_first(self, futures: set) -> tuple[set, set]: ...

    def workers_started(self) -> bool:
        """False if the workers died while starting (e.g. importing the main script failed)."""
        return True

    def cancel(self) -> None: ...

    def close(self) -> None: ...
