"""Benchmark of the simulation kernel: compile time (cold and warm cache) and one work unit.

    python benchmarks/bench_work_unit.py [--repeat 3] [--order 20] [--wheel front_outer]

Prints, for the r60 baseline case (R = 60 m, case D, friction I, default solver):
- the time to import and compile the kernels with an empty numba cache (cold) and with the
  cache filled (warm), each measured in a fresh process;
- the settling time of the case;
- the wall time of one work unit (one excited wheel, one order) as the median of --repeat
  runs, with its simulated time and the real-time factor (wall / simulated; < 1 is faster
  than real time), and the cost per time step;
- with ``--side-by-side``, the same again from a second process running at the same time
  (what two workers of a study on two cores see).
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

_WARMUP = """
import time
t = time.perf_counter()
from tramwear_cli.scenario import load_scenario
from tramwear_cli.simulation.setup import kernel_inputs
from tramwear_cli.simulation.runs import run
from tramwear_cli.units.settle import static_estimate
case = load_scenario("scenarios/r60.yaml").cases()[0].to_dict()
inputs = kernel_inputs(case)
q = static_estimate(inputs)
run(inputs, q, 0 * q, 2)
print(time.perf_counter() - t)
"""


def _compile_time(cache_dir: str) -> float:
    env = dict(os.environ, NUMBA_CACHE_DIR=cache_dir, NUMBA_NUM_THREADS="1")
    out = subprocess.run([sys.executable, "-c", _WARMUP], cwd=ROOT, env=env, check=True,
                         capture_output=True, text=True)
    return float(out.stdout.strip().splitlines()[-1])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--order", type=int, default=20)
    parser.add_argument("--wheel", default="front_outer", help="the excited wheel (default front_outer)")
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                        help="scenario override, e.g. solver.time_step_s=4e-5")
    parser.add_argument("--skip-compile", action="store_true",
                        help="leave out the compile-time measurement (about a minute; for A/B runs of the unit)")
    parser.add_argument("--side-by-side", action="store_true",
                        help="also run the same units in a second process at the same time (two workers on two "
                             "cores: how much they slow each other)")
    args = parser.parse_args()
    partner = None
    if args.side_by_side:
        argv = [a for a in sys.argv[1:] if a != "--side-by-side"]
        partner = subprocess.Popen([sys.executable, __file__, *argv, "--skip-compile"], cwd=ROOT,
                                   stdout=subprocess.PIPE, text=True)
        args.skip_compile = True

    if not args.skip_compile:
        with tempfile.TemporaryDirectory() as cache:
            cold = _compile_time(cache)
            warm = _compile_time(cache)
        print(f"import + compile, cold cache: {cold:6.1f} s")
        print(f"import + compile, warm cache: {warm:6.1f} s")

    import numpy as np

    from tramwear_cli.scenario import load_scenario
    from tramwear_cli.units.work import run_unit, settle_case

    case = load_scenario(ROOT / "scenarios/r60.yaml", overrides=args.set).cases()[0].to_dict()
    t0 = time.perf_counter()
    settled = settle_case(case)
    inputs = settled.inputs(case)   # at the step the case settled with (solver.time_step_s: auto)
    print(f"settle case (incl. baseline): {time.perf_counter() - t0:6.1f} s")
    walls = []
    for _ in range(args.repeat):
        t0 = time.perf_counter()
        rows = run_unit(case, settled, args.wheel, [args.order])
        walls.append(time.perf_counter() - t0)
    sim = float(rows["sim_time_s"].iloc[0])
    wall = float(np.median(walls))
    steps = sim / inputs.dt
    print(f"work unit ({args.wheel}, order {args.order}): median {wall:.2f} s of {args.repeat}, "
          f"simulated {sim:.3f} s, real-time factor {wall / sim:.2f}, {1e6 * wall / steps:.1f} µs per step "
          f"(dt = {inputs.dt:g} s, grid {inputs.params.nx}x{inputs.params.ny}, {inputs.model.n_dof} coordinates)")
    if partner is not None:
        print("the second process, side by side:", partner.communicate()[0].strip().splitlines()[-1])


if __name__ == "__main__":
    main()
