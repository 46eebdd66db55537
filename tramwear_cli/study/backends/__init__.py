"""Where tasks run: this process (``--jobs 1``), local worker processes, or a Dask cluster.

- ``base``: the interface (``Backend``, ``call_here``) and the check for the optional Dask packages;
- ``local``: ``InProcess`` (``--jobs 1``) and ``LocalPool`` (worker processes);
- ``dask``: ``DaskBackend``, imported only when ``--executor dask`` asks for it.
``make_backend`` picks one.
"""

from __future__ import annotations

from tramwear_cli.study.backends.base import EXECUTORS, INSTALL_HINT, Backend, DaskUnavailable, call_here, check_dask
from tramwear_cli.study.backends.local import InProcess, LocalPool


def make_backend(executor: str, jobs: int, work_module: str, warm_case: dict | None,
                 scheduler: str | None = None) -> Backend:
    if jobs < 1:
        raise ValueError(f"jobs must be at least 1, got {jobs}")
    if executor == "dask":
        from tramwear_cli.study.backends.dask import DaskBackend

        return DaskBackend(jobs, work_module, warm_case, scheduler)
    if executor != "local":
        raise ValueError(f"executor must be one of {', '.join(EXECUTORS)}, got {executor!r}")
    if jobs == 1:
        return InProcess(work_module, warm_case)
    return LocalPool(jobs, work_module, warm_case)


__all__ = ["EXECUTORS", "INSTALL_HINT", "Backend", "DaskUnavailable", "InProcess", "LocalPool", "call_here", "check_dask",
           "make_backend"]
