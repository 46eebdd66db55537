"""The third candidate cause of the configurations' ranking (issue 22, item 4): the front inner
rim roll's damping in the curve.

    python benchmarks/rim_roll_damping.py [--zeta Z] [--config B]

Configuration B's front inner rim roll mode is almost undamped in the R = 60 m curve (ζ ≈ 0.004)
and B's front inner wheel has the largest |E| of all four configurations; in D the same mode is
damped ten times more. This switches that damping alone: the linearised B (``solver.method:
linear``, r60.yaml, friction I) with a viscous damper on the front inner rim's roll alone, its
coefficient chosen so that the rim roll mode's in-curve damping ratio is D's (or ``--zeta``),
every other mode changing only by what the damper does to it. Prints the rim roll mode (f, ζ)
and the largest own |E| of both front wheels over orders 1–45 (with its order and frequency)
for B, B with the damper, and D. The damper acts on the rim's absolute roll rate, an added
rubber damping in roll (the hub's roll in B, on a rigid bridge, is a few per cent of the
rim's in that mode).
"""

from __future__ import annotations

import argparse
import dataclasses
import math
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
RIM_ROLL = "front inner rim, roll"
ROLL = 3   # the rim map's rows: ux, uy, uz, rx (roll), ry, rz


def settled_linear(config: str):
    from tramwear_cli.scenario import load_scenario
    from tramwear_cli.units.linear import linearisation_from
    from tramwear_cli.units.work import settle_case

    case = load_scenario(ROOT / "scenarios/r60.yaml", ["solver.method=linear", f"vehicle.flexibility={config}"]
                         ).cases()[0].to_dict()
    settled = settle_case(case, curves=False)
    inputs = settled.inputs(case)
    return inputs, linearisation_from(settled.linear, inputs.model.dof_labels)


def rim_roll_mode(model, a_q, a_v, near_hz: float | None = None):
    """The in-curve mode labelled as the front inner rim's roll: the one nearest ``near_hz``,
    else the least damped."""
    from tramwear_cli.linear.modes import in_curve_modes

    modes = [m for m in in_curve_modes(model, a_q, a_v, max_frequency_hz=200.0) if m.label.startswith(RIM_ROLL)]
    if not modes:
        raise SystemExit("no mode labelled as the front inner rim's roll")
    return min(modes, key=lambda m: abs(m.frequency_hz - near_hz)) if near_hz else max(modes, key=lambda m: -m.damping_ratio)


def with_roll_damper(inputs, lin, coefficient: float):
    """``lin`` with a damper of ``coefficient`` (N m s/rad) on the front inner rim's roll:
    A_v − M⁻¹ c r rᵀ, r the rim map's roll row (rad of rim roll per unit of each coordinate)."""
    r = inputs.structure.rim_map[1][ROLL]
    extra = np.linalg.solve(inputs.model.M, coefficient * np.outer(r, r))
    return dataclasses.replace(lin, A_v=lin.A_v - extra)


def largest_e(inputs, lin, wheel: int) -> tuple[float, int, float]:
    """(E, order, Hz) of the largest own |E| of ``wheel`` over orders 1–45."""
    from tramwear_cli.linear.response import harmonic_response

    orders = np.arange(1, 46)
    e = np.array([harmonic_response(lin, wheel, float(o), inputs).tendency(wheel) for o in orders])
    k = int(np.argmax(np.abs(e)))
    return float(e[k]), int(orders[k]), float(orders[k] * lin.rolling_rate[wheel] / (2 * math.pi))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--zeta", type=float, default=None, help="target damping ratio (default: D's)")
    args = parser.parse_args()
    b_inputs, b_lin = settled_linear("B")
    d_inputs, d_lin = settled_linear("D")
    b_mode = rim_roll_mode(b_inputs.model, b_lin.A_q, b_lin.A_v)
    d_mode = rim_roll_mode(d_inputs.model, d_lin.A_q, d_lin.A_v, near_hz=b_mode.frequency_hz)
    target = d_mode.damping_ratio if args.zeta is None else args.zeta
    # bisection in log(coefficient) on the mode's damping ratio
    lo, hi = 1.0, 1.0e7
    for _ in range(60):
        mid = math.sqrt(lo * hi)
        zeta = rim_roll_mode(b_inputs.model, b_lin.A_q, with_roll_damper(b_inputs, b_lin, mid).A_v,
                             near_hz=b_mode.frequency_hz).damping_ratio
        lo, hi = (mid, hi) if zeta < target else (lo, mid)
    damped = with_roll_damper(b_inputs, b_lin, math.sqrt(lo * hi))
    d_mode_b = rim_roll_mode(b_inputs.model, damped.A_q, damped.A_v, near_hz=b_mode.frequency_hz)
    print(f"damper on the front inner rim's roll: {math.sqrt(lo * hi):.4g} N m s/rad")
    rows = [("B", b_inputs, b_lin, b_mode), ("B + roll damper", b_inputs, damped, d_mode_b), ("D", d_inputs, d_lin, d_mode)]
    print(f"{'configuration':>16}  {'rim roll f, zeta':>18}  {'front outer max E (order, Hz)':>32}  {'front inner max E (order, Hz)':>32}")
    for name, inputs, lin, mode in rows:
        cells = []
        for w in (0, 1):
            e, o, f = largest_e(inputs, lin, w)
            cells.append(f"{e:+.3e} ({o}, {f:.1f} Hz)")
        print(f"{name:>16}  {mode.frequency_hz:7.1f} Hz, {mode.damping_ratio:.4f}  {cells[0]:>32}  {cells[1]:>32}")


if __name__ == "__main__":
    main()
