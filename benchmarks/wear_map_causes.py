"""Which of the wear map's features sets the ranking of the configurations' ETCs at R = 60 m.

    python benchmarks/wear_map_causes.py [B C D]

For configurations B, C, D (friction I, r60.yaml, ``solver.method: linear``, orders 1-45) prints
each front wheel's largest |E| (and its order) with Jendel's map and with one of its features
switched off at a time, as wear-map files in examples/wear_maps/:
- ``jendel_without_k1.txt``: no seizure region K1 (k independent of the pressure);
- ``jendel_without_velocity_steps.txt``: k of K2 at every sliding velocity below 0.8 H.
This is the study behind docs/findings.md, "Whether the flexible bridge and the resilient wheel
amplify each other".
"""

from __future__ import annotations

import sys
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


def largest_e(case: dict, settled, wheel: str) -> tuple[float, int]:
    """(E of largest magnitude, its order) of OOR on ``wheel``, its own wear."""
    from tramwear_cli.etc import evolution_tendency
    from tramwear_cli.units.work import run_unit

    rows = run_unit(case, settled, wheel, list(range(1, 46)))
    own = rows[rows.wheel == wheel]
    e = np.array([evolution_tendency(np.asarray(r.wear_m), np.asarray(r.initial_m), int(r.order),
                                     wear_is_bin_average=True).evolution_tendency for _, r in own.iterrows()])
    k = int(np.argmax(np.abs(e)))
    return float(e[k]), int(own.order.iloc[k])


def main() -> None:
    from tramwear_cli.scenario import load_scenario
    from tramwear_cli.units.work import settle_case

    configs = sys.argv[1:] or ["B", "C", "D"]
    for name, overrides in VARIANTS.items():
        for config in configs:
            t0 = time.perf_counter()
            case = load_scenario(ROOT / "scenarios/r60.yaml", ["solver.method=linear", f"vehicle.flexibility={config}",
                                                                 *overrides]).cases()[0].to_dict()
            settled = settle_case(case)
            found = [f"{wheel} {e:+.3g} (order {order})" for wheel in ("front_outer", "front_inner")
                     for e, order in [largest_e(case, settled, wheel)]]
            print(f"{name:14s} {config}: " + "; ".join(found) + f"  [{time.perf_counter() - t0:.0f} s]", flush=True)


if __name__ == "__main__":
    main()
