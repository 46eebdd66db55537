"""The start of a unit (``solver.unit_start``): E after the linear start against the rest start.

    python benchmarks/unit_start.py [--wheel front_outer] [--orders 2,5,12,17,27,40] [--set KEY=VALUE ...]

For the r60 case (scenarios/r60.yaml plus --set overrides), settled once, and each order on
the excited wheel, E of the unit's own recording run (``units.recipes.recording_run``):
- rest start (OOR ramped in) after its own transient (``linear.transient``'s rule) and after
  twice it (the reference);
- linear start (on the linear steady response) after 0, 0.05 (the default) and 0.2 s.
Prints E per variant and order and the largest difference of each from the reference, and
of the linear start at 0 s from 0.2 s, in % of the reference's max |E| over the orders.
"""

from __future__ import annotations

import argparse
import dataclasses
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]


def main() -> None:
    from tramwear_cli.etc import evolution_tendency, harmonic_deviation
    from tramwear_cli.scenario import load_scenario
    from tramwear_cli.scenario.schema import REST_START_TRANSIENT_S
    from tramwear_cli.units.recipes import recording_run, transient_for
    from tramwear_cli.units.work import settle_case
    from tramwear_cli.wheels import WHEELS

    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--wheel", default="front_outer", choices=WHEELS)
    ap.add_argument("--orders", default="2,5,12,17,27,40")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    args = ap.parse_args()
    orders = [int(o) for o in args.orders.split(",")]
    case = load_scenario(ROOT / "scenarios/r60.yaml", overrides=args.set + ["solver.unit_start=linear"]).cases()[0].to_dict()
    settled = settle_case(case)
    linear = settled.inputs(case)
    rest = dataclasses.replace(linear, linear_start=False, transient_s=REST_START_TRANSIENT_S)
    w = WHEELS.index(args.wheel)
    amplitude = float(case["excitation"]["amplitude_m"])
    amp = np.zeros(4)
    amp[w] = amplitude

    def tendency(inputs, order, transient):
        out = recording_run(inputs, settled, amp, np.full(4, float(order)), transient)
        assert out.ok, out.reason
        wear = out.wear_per_revolution() - settled.baseline_wear
        return evolution_tendency(wear[w], harmonic_deviation(order, linear.n_bins, amplitude), order,
                                  wear_is_bin_average=True).evolution_tendency

    names = ["rest", "rest 2x (ref)", "linear 0 s", "linear 0.05 s", "linear 0.2 s"]
    table = {}
    for order in orders:
        t_rest = transient_for(rest, settled, w, float(order))
        table[order] = [tendency(rest, order, t_rest), tendency(rest, order, 2 * t_rest),
                        tendency(linear, order, 0.0), tendency(linear, order, 0.05), tendency(linear, order, 0.2)]
        print(f"order {order:2d} (rest transient {t_rest:.3f} s): "
              + "  ".join(f"{n} {e:+.5e}" for n, e in zip(names, table[order])), flush=True)
    E = np.array([table[o] for o in orders])
    scale = np.abs(E[:, 1]).max()
    print(f"{args.wheel} {args.set}: largest difference in % of max |E| = {scale:.4e}:")
    for i in (0, 2, 3, 4):
        print(f"  {names[i]:>14} against the reference: {100 * np.abs(E[:, i] - E[:, 1]).max() / scale:.3f} %")
    print(f"  linear 0 s against linear 0.2 s: {100 * np.abs(E[:, 2] - E[:, 4]).max() / scale:.3f} %")


if __name__ == "__main__":
    main()
