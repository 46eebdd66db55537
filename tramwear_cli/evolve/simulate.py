"""``tramwear evolve``'s simulation of one step: the recording run of a settled case with the
current OOR on the wheels (``units.recipes.spectrum_run``), as the closed loop takes it
(``evolve.loop.Simulate``)."""

from __future__ import annotations

import numpy as np

from tramwear_cli.evolve.loop import StepWear
from tramwear_cli.scenario.schema import CaseModel
from tramwear_cli.units.recipes import spectrum_run
from tramwear_cli.simulation.records import stat_values
from tramwear_cli.units.state import SettledState


def spectrum_simulator(case: CaseModel | dict, settled: SettledState):
    """``tramwear evolve``'s simulation of one step: the wear per revolution of every wheel
    with the current OOR on the wheels (``evolve.loop.Simulate``)."""
    case = CaseModel.from_resolved(case)

    def simulate(amplitudes_m, orders, phases_rad) -> StepWear:
        out = spectrum_run(case, settled, amplitudes_m, orders, phases_rad)
        radius = np.array([stat_values(out.stats[w])["rolling_radius_m"] for w in range(4)])
        return StepWear(out.wear_per_revolution(), np.nan_to_num(radius), ok=out.ok, reason=out.reason)

    return simulate
