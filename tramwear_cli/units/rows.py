"""The rows of a work unit: the contract of the per-unit result files (``study.columns``).

``unit_rows`` turns a unit's OOR runs (``units.recipes.unit_runs``) into one row per
(order, measured wheel): the circumferential wear of every wheel minus the baseline of the
settled state (docs/design.md §2: subtracting the baseline removes transients and numerical
noise that the OOR does not cause), the contact statistics of the recording and whether the
response stayed linear in the OOR (``linear_validity``). ``solver.method: linear`` gives
the same rows from the linearisation (``units.linear.linear_rows``).
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from tramwear_cli.etc import harmonic_deviation
from tramwear_cli.scenario.schema import CaseModel
from tramwear_cli.simulation.records import STAT_COLUMNS, stat_values  # noqa: F401 - STAT_COLUMNS: the rows' columns
from tramwear_cli.wheels import WHEELS
from tramwear_cli.units.recipes import UnitRuns
from tramwear_cli.units.state import SettledState


LINEAR_FORCE_BAND = 0.10
"""Largest relative excursion of the excited wheel's normal force from its no-OOR mean for
which a unit counts as linear. Hertz's law N ∝ δ^{3/2} gives N/N0 = 1 + (3/2)x + (3/8)x² + …
for a relative approach change x, so the quadratic term is (1/6)(ΔN/N0) of the linear one:
≤ 1.7 % at the band's edge. At 1 µm on r60 the excursion is ≤ 1.3 % (order 26, inner wheel)."""


def linear_validity(stats: np.ndarray, baseline_stats: np.ndarray, excited: int) -> str:
    """Why a unit's response is not linear in its OOR ("" when it is): a wheel that lost
    contact during the recording, or an excited wheel whose normal force left
    ``LINEAR_FORCE_BAND`` around its no-OOR mean."""
    for w, name in enumerate(WHEELS):
        st = stat_values(stats[w])
        if not (st["normal_force_min_n"] > 0.0):
            return (f"{name} lost contact during the recording (normal force down to 0 N, "
                    f"{st['patches_mean']:.2f} patches on average)")
    st = stat_values(stats[excited])
    mean0 = stat_values(baseline_stats[excited])["normal_force_mean_n"]
    excursion = max(mean0 - st["normal_force_min_n"], st["normal_force_max_n"] - mean0) / mean0
    if excursion > LINEAR_FORCE_BAND:
        return (f"normal force of {WHEELS[excited]} ranged {st['normal_force_min_n']:.0f}-"
                f"{st['normal_force_max_n']:.0f} N, beyond ±{LINEAR_FORCE_BAND:.0%} of its mean "
                f"{mean0:.0f} N without OOR: the response is not linear in the OOR")
    return ""


def unit_rows(case: CaseModel | dict, settled: SettledState, runs: UnitRuns) -> pd.DataFrame:
    """The rows of a unit: each OOR run's wear minus the baseline of ``settled`` (which
    ``run_baseline`` has completed), its statistics and whether it stayed linear."""
    if runs.rows is not None:
        return runs.rows
    wheel = runs.wheel
    w_exc = WHEELS.index(wheel)
    amplitude, n_bins, dt = runs.amplitude_m, runs.n_bins, runs.time_step_s
    rows = []
    for run_ in runs.runs:
        out, order = run_.out, run_.order
        wear = out.wear_per_revolution() - settled.baseline_wear
        sim_time = out.steps * dt
        status, reason = ("ok", "") if out.ok else ("failed", out.reason)
        if out.ok:
            nonlinear = linear_validity(out.stats, settled.baseline_stats, w_exc)
            if nonlinear:
                status, reason = "nonlinear", nonlinear
        for w, name in enumerate(WHEELS):
            # Sampled at the bin centres, where the accumulated bin averages stand.
            initial = harmonic_deviation(order, n_bins, amplitude) if w == w_exc else np.zeros(n_bins)
            row = {
                "excited_wheel": wheel, "order": order, "wheel": name,
                "status": status, "reason": reason,
                "amplitude_m": amplitude, "speed_mps": runs.speed_mps,
                "n_bins": n_bins,
                "wear_m": wear[w].tolist() if out.ok else [float("nan")] * n_bins,
                "initial_m": initial.tolist(),
            }
            row.update(stat_values(out.stats[w]))
            row.update({"revolutions": float(out.revolutions[w]), "time_step_s": dt,
                        "settle_residual_rate": settled.residual_rate, "transient_s": run_.transient_s,
                        "sim_time_s": sim_time, "wall_time_s": run_.wall_time_s, "method": "time"})
            rows.append(row)
    return pd.DataFrame(rows)
