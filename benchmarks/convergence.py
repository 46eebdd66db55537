"""Convergence and linearity study of the ETC: E per order under changed numerical settings.

    python benchmarks/convergence.py --orders 3,9,17,30,42 --set solver.time_step_s=1e-5 ...
    python benchmarks/convergence.py --amplitude-ratio 2     # linearity: E at 2·A0 vs A0

Prints E (un-normalised, per revolution) of the excited wheel per order for the reference
settings (scenarios/r60.yaml plus --base overrides) and for each variant, and the largest
difference relative to the reference curve's max |E| over the listed orders.
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]


def etc_for(overrides, orders, wheel, amplitude_scale=1.0):
    from tramwear_cli.etc import evolution_tendency
    from tramwear_cli.scenario import load_scenario
    from tramwear_cli.units.work import run_unit, settle_case

    case = load_scenario(ROOT / "scenarios/r60.yaml", overrides=overrides).cases()[0].to_dict()
    case["excitation"]["amplitude_m"] *= amplitude_scale
    t0 = time.perf_counter()
    settled = settle_case(case)
    rows = run_unit(case, settled, wheel, orders)
    own = rows[rows.wheel == wheel]
    out = {}
    for _, r in own.iterrows():
        e = evolution_tendency(np.asarray(r.wear_m), np.asarray(r.initial_m), int(r.order), wear_is_bin_average=True)
        out[int(r.order)] = (e.evolution_tendency, e.phase_deg, e.amplitude_ratio)
    return out, time.perf_counter() - t0


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--orders", default="3,9,17,30,42")
    ap.add_argument("--wheel", default="front_outer")
    ap.add_argument("--base", action="append", default=[], metavar="KEY=VALUE", help="override for all runs")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                    help="one variant per --set (overrides within one variant separated by ';')")
    ap.add_argument("--amplitude-ratio", type=float, default=None, help="variant with the OOR amplitude scaled")
    ap.add_argument("--json", type=Path, default=None)
    args = ap.parse_args()
    orders = [int(o) for o in args.orders.split(",")]
    ref, wall = etc_for(args.base, orders, args.wheel)
    print(f"reference {args.base}: {wall:.1f} s")
    scale = max(abs(v[0]) for v in ref.values())
    results = {"reference": {"overrides": args.base, "E": ref}}
    variants = [(s, args.base + s.split(";"), 1.0) for s in args.set]
    if args.amplitude_ratio:
        variants.append((f"amplitude x{args.amplitude_ratio:g}", args.base, args.amplitude_ratio))
    for name, overrides, amp in variants:
        var, wall = etc_for(overrides, orders, args.wheel, amp)
        diff = max(abs(var[o][0] - ref[o][0]) for o in orders) / scale
        results[name] = {"overrides": overrides, "E": var, "max_diff_rel": diff}
        print(f"variant {name}: {wall:.1f} s, max |dE| / max |E_ref| = {diff:.3f}")
    print("order   " + "  ".join(f"{n[:22]:>24s}" for n in results))
    for o in orders:
        print(f"{o:5d}   " + "  ".join(f"{r['E'][o][0]:+.3e} ({r['E'][o][1]:5.1f}°)" for r in results.values()))
    if args.json:
        args.json.write_text(json.dumps(results, indent=1, default=str))


if __name__ == "__main__":
    main()
