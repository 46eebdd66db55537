"""Which of the wear map's features sets the ranking of the configurations' ETCs at R = 60 m.

    python benchmarks/wear_map_causes.py [--time] [B C D]

For configurations B, C, D (friction I, r60.yaml, ``solver.method: linear``, orders 1-45) prints
each front wheel's largest |E| (and its order) with Jendel's map and with one of its features
switched off at a time, as wear-map files in examples/wear_maps/:
- ``jendel_without_k1.txt``: no seizure region K1 (k independent of the pressure);
- ``jendel_without_velocity_steps.txt``: k of K2 at every sliding velocity below 0.8 H.
``--time`` adds the time domain's E at each of those orders (1 µm OOR, the default solver).
This is the study behind docs/findings.md, "Whether the flexible bridge and the resilient wheel
amplify each other".
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
MAPS = ROOT / "examples" / "wear_maps"
VARIANTS = {
    "Jendel": [],
    "no K1": [f"contact.wear_map={MAPS / 'jendel_without_k1.txt'}"],
    "no K2/K3 step": [f"contact.wear_map={MAPS / 'jendel_without_velocity_steps.txt'}"],
}


def own_e(case: dict, settled, wheel: str, orders: list[int]) -> tuple[np.ndarray, np.ndarray]:
    """(orders, E) of OOR on ``wheel``, its own wear."""
    from tramwear_cli.etc import evolution_tendency
    from tramwear_cli.units.work import run_unit

    rows = run_unit(case, settled, wheel, orders)
    own = rows[rows.wheel == wheel]
    e = np.array([evolution_tendency(np.asarray(r.wear_m), np.asarray(r.initial_m), int(r.order),
                                     wear_is_bin_average=True).evolution_tendency for _, r in own.iterrows()])
    return own.order.to_numpy(), e


def case_of(config: str, overrides: list[str], method: str) -> dict:
    from tramwear_cli.scenario import load_scenario

    return load_scenario(ROOT / "scenarios/r60.yaml", [f"solver.method={method}", f"vehicle.flexibility={config}",
                                                       *overrides]).cases()[0].to_dict()


def main() -> None:
    from tramwear_cli.units.work import settle_case

    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("configs", nargs="*", default=["B", "C", "D"])
    parser.add_argument("--time", action="store_true", help="also the time domain at each largest order")
    args = parser.parse_args()
    for name, overrides in VARIANTS.items():
        for config in args.configs:
            t0 = time.perf_counter()
            case = case_of(config, overrides, "linear")
            settled = settle_case(case)
            found = []
            for wheel in ("front_outer", "front_inner"):
                orders, e = own_e(case, settled, wheel, list(range(1, 46)))
                k = int(np.argmax(np.abs(e)))
                found.append((wheel, int(orders[k]), float(e[k])))
            if args.time:
                timed = case_of(config, overrides, "time")
                state = settle_case(timed)
                found = [(w, o, e, float(own_e(timed, state, w, [o])[1][0])) for w, o, e in found]
            text = "; ".join(f"{f[0]} {f[2]:+.3g} (order {f[1]})" + (f" [time {f[3]:+.3g}]" if args.time else "")
                             for f in found)
            print(f"{name:14s} {config}: {text}  [{time.perf_counter() - t0:.0f} s]", flush=True)


if __name__ == "__main__":
    main()
