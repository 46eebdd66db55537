"""Where the axle bridge's bending modes sit in the curve for given free-bridge targets.

    python benchmarks/bridge_reading.py [--flexibility D] 21,50 15,45 14,46

For each pair of targets (Hz) of the free bridge's 1st and 2nd bending (its two section
stiffnesses tuned to them, ``vehicle.axle_bridge.tuned_bridge``), settles the r60 case
(R = 60 m, 0.65 m/s², friction I) to its Newton steady state, linearises it and prints the
bending modes of both bridges in the curve (``linear.modes``: frequency, damping, label).
A pair the two-stiffness beam cannot reach is said so. This is the study behind
docs/findings.md, "①: the other reading of 21 and 50 Hz".
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

from threadpoolctl import threadpool_limits

ROOT = Path(__file__).resolve().parents[1]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("targets", nargs="+", metavar="F1,F2", help="free-bridge 1st and 2nd bending (Hz)")
    parser.add_argument("--flexibility", default="D", choices=["C", "D"])
    args = parser.parse_args()

    from tramwear_cli.linear.jacobian import acceleration_jacobians
    from tramwear_cli.linear.modes import in_curve_modes
    from tramwear_cli.scenario import load_scenario
    from tramwear_cli.simulation.setup import kernel_inputs
    from tramwear_cli.units.settle import steady_curving_state
    from tramwear_cli.vehicle.parameters import DEFAULT_PARAMETERS

    case = load_scenario(ROOT / "scenarios/r60.yaml", [f"vehicle.flexibility={args.flexibility}"]).cases()[0].to_dict()
    for text in args.targets:
        f1, f2 = (float(x) for x in text.split(","))
        params = DEFAULT_PARAMETERS.with_(bridge_mode1_hz=f1, bridge_mode2_hz=f2)
        t0 = time.perf_counter()
        try:
            with threadpool_limits(limits=1):
                inputs = kernel_inputs(case, params)
                q, v, steady = steady_curving_state(inputs)
                a_q, a_v = acceleration_jacobians(inputs, q, v)
                modes = in_curve_modes(inputs.model, a_q, a_v, max_frequency_hz=200.0)
        except RuntimeError as exc:   # the tuning's own message: targets out of the beam's reach
            print(f"free bridge {f1:g} / {f2:g} Hz: {exc}")
            continue
        print(f"free bridge {f1:g} / {f2:g} Hz, configuration {args.flexibility} "
              f"({'steady state' if steady else 'relaxed state'}, {time.perf_counter() - t0:.1f} s):")
        for m in modes:
            if "bridge" in m.label and "bending" in m.label:
                print(f"  {m.frequency_hz:7.2f} Hz  zeta {m.damping_ratio:.3f}  {m.label}")


if __name__ == "__main__":
    main()
