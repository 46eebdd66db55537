"""The Dask executor: tasks on a ``distributed`` cluster (issue 15).

Without a scheduler address a ``LocalCluster`` of ``jobs`` single-threaded worker processes
is started (and closed at the end); with one, the tasks go to that cluster. Workers run the
same tasks as local ones (``study.tasks``) and return the settled states and the units'
rows; only this process writes the store. A settled state (≈ 0.5 MB with the linear model
its runs start from) goes with each unit task, as to a local worker: a state held on one worker as
a Dask future drew the case's units to that worker (the scheduler places a task where its
inputs are) while the others idled, and a worker's death lost it. A worker plugin imports the work functions
and loads the compiled kernels once per worker. When a worker dies, the scheduler runs its
task again elsewhere; after ``distributed.scheduler.allowed-failures`` deaths the task
fails with ``KilledWorker`` and the unit is recorded as failed with that reason.
"""

from __future__ import annotations

import logging
import threading
import uuid
from typing import Callable

from tramwear_cli.study.backends.base import Backend, DaskUnavailable, check_dask
from tramwear_cli.study.tasks import WORKER_ENV, warm_up, warm_up_before_workers

CONNECT_TIMEOUT_S = 20

WORKER_SATURATION = 1.0
"""Tasks the local cluster's scheduler sends to a worker per thread. Dask's default (1.1,
rounded up: two per single-threaded worker) queued a second unit on a busy worker while the
other idled: work stealing could not take it back, since the unit's numba kernel held the
GIL and the busy worker's event loop did not answer until the unit ended (seen: 3-4 s idle
per stolen unit). The integrator now releases the GIL; one task per thread still leaves
nothing to steal back."""

QUIET_CLUSTER = {
    "distributed.admin.tick.interval": "1s",
    "distributed.admin.system-monitor.interval": "5s",
    "distributed.worker.memory.monitor-interval": "1s",
    "distributed.scheduler.work-stealing": False,
}
"""The local cluster's own periodic work, made rare: the event-loop tick (20 ms by default),
the system monitor (0.5 s), the workers' memory monitor (0.1 s) and work stealing (0.1 s;
nothing to steal with one task per worker thread in flight, ``WORKER_SATURATION``). On two
cores they took CPU from the units: the full r60 took 55.4 s with Dask's defaults and 52.5 s
with these (medians of 3, interleaved; docs/performance.md "Dask"). None of them changes
what a task computes."""

try:
    from distributed import WorkerPlugin as _PluginBase
except ImportError:  # DaskBackend() then says what to install (check_dask)
    _PluginBase = object


class WarmUp(_PluginBase):
    """Worker plugin: import the work functions and load their kernels when a worker starts."""

    idempotent = True
    name = "tramwear-warm-up"

    def __init__(self, work_module: str, case: dict | None):
        self.work_module, self.case = work_module, case

    def setup(self, worker) -> None:
        warm_up(self.work_module, self.case)



class DaskBackend(Backend):
    """A ``LocalCluster`` starts in a background thread (scheduler, worker processes, their
    imports and kernels: seconds) while this process settles the first case, as the local
    executor does while its workers start; a remote scheduler is connected to at once."""

    name = "dask"
    # ``window``: one task per worker thread in flight, for the same reason as
    # ``WORKER_SATURATION`` (which a remote scheduler is started with, see the README).

    def __init__(self, jobs: int, work_module: str, warm_case: dict | None, scheduler: str | None):
        check_dask()
        self.cluster = self.client = None
        self.futures: set = set()
        self._plugin = WarmUp(work_module, warm_case)
        self._failure: BaseException | None = None
        self._starting: threading.Thread | None = None
        if scheduler is None:
            warm_up_before_workers(work_module, warm_case)   # a first run: compile once, here
            self.settles_in_parent = True
            self.window = jobs
            self.scheduler = "LocalCluster (starting)"
            self._starting = threading.Thread(target=self._start_local, args=(jobs,), name="tramwear-dask-start",
                                              daemon=True)
            self._starting.start()
            return
        from distributed import Client

        try:
            self.client = Client(scheduler, timeout=CONNECT_TIMEOUT_S)
        except (OSError, TimeoutError, ValueError) as exc:
            raise DaskUnavailable(f"--scheduler {scheduler}: cannot connect to a Dask scheduler there ({exc})") from None
        self.scheduler = scheduler
        self.client.register_plugin(self._plugin, name=WarmUp.name)
        self.window = max(sum(self.client.nthreads().values()), 1)

    def _start_local(self, jobs: int) -> None:
        import dask
        from distributed import Client, LocalCluster

        try:
            with dask.config.set({"distributed.nanny.pre-spawn-environ": dict(WORKER_ENV),
                                  "distributed.scheduler.worker-saturation": WORKER_SATURATION, **QUIET_CLUSTER}):
                self.cluster = LocalCluster(n_workers=jobs, threads_per_worker=1, processes=True,
                                            dashboard_address=":0", silence_logs=logging.ERROR)
            self.client = Client(self.cluster)
            self.scheduler = f"LocalCluster {self.cluster.scheduler_address}"
            self.client.register_plugin(self._plugin, name=WarmUp.name)
        except BaseException as exc:  # noqa: BLE001 - raised in the main thread by _ready()
            self._failure = exc

    def _ready(self) -> None:
        if self._starting is not None:
            self._starting.join()
            self._starting = None
        if self._failure is not None:
            raise self._failure

    def submit(self, fn: Callable, *args, label: str = ""):
        self._ready()
        future = self.client.submit(fn, *args, pure=False, key=_key(fn.__name__, label))
        self.futures.add(future)
        return future

    def wait_first(self, futures: set) -> tuple[set, set]:
        from distributed import wait

        done, pending = wait(list(futures), return_when="FIRST_COMPLETED")
        self.futures -= set(done)
        return set(done), set(pending)

    def cancel(self) -> None:
        if self._starting is not None:
            self._starting.join()
        if self.futures:
            self.client.cancel(list(self.futures), force=True)
        self.futures.clear()
        self.close()

    def close(self) -> None:
        if self._starting is not None:
            self._starting.join()
            self._starting = None
        client, self.client = getattr(self, "client", None), None
        if client is not None:
            client.close()
        if self.cluster is not None:
            self.cluster.close()
            self.cluster = None


def _key(name: str, label: str) -> str:
    return f"{name}-{label}-{uuid.uuid4().hex[:8]}"

