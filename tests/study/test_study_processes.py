"""Worker processes (issue 14, points 8 and 10): they end when `tramwear run` is killed, and a
script that starts a run without the `__main__` guard is refused with a clear message."""

import os
import subprocess
import sys
import time
from pathlib import Path

import pytest
from helpers.cli import EXECUTORS, SCENARIOS, subprocess_env

ENV = subprocess_env()

linux_only = pytest.mark.skipif(not Path("/proc/self/stat").is_file(), reason="reads the process table from /proc")


def _stat(pid: int) -> list[str] | None:
    try:
        text = Path(f"/proc/{pid}/stat").read_text()
    except OSError:
        return None
    return text.rsplit(")", 1)[1].split()  # [state, ppid, ...]


def _descendants(pid: int) -> list[int]:
    """Children, grandchildren, ... (local workers are forked by a fork server, a child)."""
    parents = {}
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            stat = _stat(int(entry.name))
            if stat is not None:
                parents[int(entry.name)] = int(stat[1])
    out, frontier = [], {pid}
    while frontier:
        frontier = {p for p, parent in parents.items() if parent in frontier}
        out.extend(sorted(frontier))
    return out


def _alive(pid: int) -> bool:
    stat = _stat(pid)
    return stat is not None and stat[0] != "Z"  # a zombie has ended, only not been reaped


@linux_only
@pytest.mark.parametrize("executor", EXECUTORS)
def test_workers_end_when_the_run_is_killed(tmp_path, executor):
    """kill -9 of `tramwear run --jobs 2`: its worker processes and the multiprocessing
    resource tracker end by themselves within seconds."""
    store = tmp_path / "s"
    env = subprocess_env(TRAMWEAR_FAKE_SLEEP_S="0.5")
    cmd = [sys.executable, "-m", "helpers.cli_with_fake_work", "run", str(SCENARIOS / "r60.yaml"),
           "--out", str(store), "--jobs", "2", "--orders", "1-20", "--executor", executor]
    proc = subprocess.Popen(cmd, env=env, cwd=tmp_path, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        deadline = time.time() + 120
        while time.time() < deadline and len(list(store.glob("units/*/*.parquet"))) < 2:
            time.sleep(0.1)
        children = _descendants(proc.pid)
        assert len(children) >= 3, children  # two workers and the resource tracker (and the fork server)
        proc.kill()
        proc.wait(10)
        deadline = time.time() + 15
        while time.time() < deadline and any(_alive(p) for p in children):
            time.sleep(0.1)
        orphans = [p for p in children if _alive(p)]
        for pid in orphans:  # do not leave them behind when the test fails
            os.kill(pid, 9)
        assert not orphans, f"processes left running after kill -9 of the run: {orphans}"
    finally:
        if proc.poll() is None:
            proc.kill()


SCRIPT = """
import sys
from helpers.studies import small_scenario
from tramwear_cli.study.runner import execute_run
from tramwear_cli.study.store import ResultStore

def main():
    summary = execute_run(small_scenario(orders="1-2"), ResultStore(sys.argv[1]), jobs=2,
                          work_module="helpers.fake_work")
    print("done", summary.counts["ok"])

{call}
"""


def test_a_script_without_the_main_guard_is_refused_clearly(tmp_path):
    unguarded = tmp_path / "unguarded.py"
    unguarded.write_text(SCRIPT.format(call="main()"))
    result = subprocess.run([sys.executable, str(unguarded), str(tmp_path / "a")], env=ENV, cwd=tmp_path,
                            capture_output=True, text=True, timeout=180)
    assert result.returncode != 0
    assert (f"execute_run() was called while a worker process imported {unguarded}; worker processes re-import "
            "the main script, so a script that starts a run must do it under `if __name__ == \"__main__\":`"
            in result.stderr), result.stderr
    assert "in use by" not in result.stderr  # not the confusing lock error of a second run
    assert "BrokenProcessPool: the worker processes ended while starting" in result.stderr  # the parent says so too

    guarded = tmp_path / "guarded.py"
    guarded.write_text(SCRIPT.format(call='if __name__ == "__main__":\n    main()'))
    result = subprocess.run([sys.executable, str(guarded), str(tmp_path / "b")], env=ENV, cwd=tmp_path,
                            capture_output=True, text=True, timeout=180)
    assert result.returncode == 0, result.stderr
    assert "done 4" in result.stdout


def test_the_readme_python_api_example_is_a_guarded_script():
    readme = (SCENARIOS.parent / "README.md").read_text()
    block = readme.split("## Python API", 1)[1].split("```python", 1)[1].split("```", 1)[0]
    compile(block, "README.md", "exec")
    assert 'if __name__ == "__main__":' in block and "execute_run(" in block.split("def main", 1)[1]


POOL_START = """
import os, sys, threading, time
from pathlib import Path
from tramwear_cli.study.backends.local import LocalPool


def main():
    gate = Path(sys.argv[1])
    opened = []
    def open_gate():
        gate.touch()
        opened.append(time.monotonic())
    threading.Timer(2.0, open_gate).start()
    pool = LocalPool(2, "helpers.gated_work", None)
    returned = time.monotonic()
    ran = [pool.submit(os.getpid).result(timeout=120) for _ in range(4)]
    pool.close()
    print("tasks run:", len(ran))
    print("returned before the workers were ready:", not opened or returned < opened[0])


if __name__ == "__main__":
    main()
"""


def test_the_pool_starts_while_this_process_works(tmp_path):
    """Issue 14 point 15: starting a local worker waits until the fork server (or the worker)
    has imported the work functions; the pool must start beside this process, which settles
    the first case meanwhile, not block it. The work module here cannot be imported until a
    timer opens its gate 2 s later, so a blocking start returns only after the gate opened."""
    gate = tmp_path / "gate"
    script = tmp_path / "pool_start.py"
    script.write_text(POOL_START)
    result = subprocess.run([sys.executable, str(script), str(gate)], env=dict(ENV, TRAMWEAR_GATE=str(gate)),
                            cwd=tmp_path, capture_output=True, text=True, timeout=180)
    assert result.returncode == 0, result.stderr
    assert "tasks run: 4" in result.stdout  # the pool works once the gate is open
    assert "returned before the workers were ready: True" in result.stdout, result.stdout
