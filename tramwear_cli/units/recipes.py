"""The run recipes of a work unit: what is integrated from a settled state.

- ``recording_run``: the transient, then the recording window, from the linear steady
  response to the run's OOR (``solver.unit_start: linear``) or from rest with the OOR
  ramped in; the baseline (no OOR, ``units.settle.run_baseline``) and every OOR run are one;
- ``unit_runs``: the OOR runs of a unit's orders on its excited wheel, each with its own
  transient (``transient_for``); for ``solver.method: linear`` the unit's finished rows from
  the case's linearisation instead (``units.linear``);
- ``oor_wear``, ``spectrum_run``: OOR on several wheels at once, or an arbitrary OOR
  (``tramwear evolve``, ``evolve.simulate``).
The rows of a unit are made from its runs by ``units.rows``.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np
import pandas as pd
from threadpoolctl import threadpool_limits  # one BLAS thread: same bits in every process (units.settle)

from tramwear_cli.linear.response import periodic_start
from tramwear_cli.linear.transient import transient_s as unit_transient_s
from tramwear_cli.scenario.schema import CaseModel
from tramwear_cli.simulation import layout as L
from tramwear_cli.simulation.runs import RunOutput, recording_steps, run
from tramwear_cli.simulation.setup import KernelInputs
from tramwear_cli.wheels import WHEELS, wheelset_partner
from tramwear_cli.units.linear import is_linear, linear_rows, linearisation_from
from tramwear_cli.units.state import SettledState


def recording_run(inputs: KernelInputs, settled: SettledState, oor_amp=None, oor_order=None,
                  transient: float | None = None, harmonics=None, wear_wheels=None) -> RunOutput:
    """The transient, then the recording window, from the settled state. ``oor_amp``,
    ``oor_order``: (4,) amplitude (m) and order of the OOR of each wheel; ``harmonics``:
    (amplitudes, orders, phases), each (4, m), of an arbitrary OOR per wheel; ``transient``:
    its length (s), default ``solver.transient_s``; ``wear_wheels``: (4,) booleans, the wheels
    whose wear is evaluated (default all). With ``solver.unit_start: linear`` the run
    starts on the linear steady response to that OOR, at full amplitude (``start_state``);
    with ``rest`` at the settled state, the OOR ramped in over the first half of
    ``solver.transient_s``."""
    n_transient = int(round((inputs.transient_s if transient is None else transient) / inputs.dt))
    n_record = recording_steps(inputs, inputs.revolutions)
    q, v = start_state(inputs, settled, oor_amp, oor_order, harmonics)
    return run(inputs, q, v, n_transient + n_record, oor_amp=oor_amp, oor_order=oor_order,
               ramp_s=0.0 if inputs.linear_start else 0.5 * inputs.transient_s, record_from_step=n_transient,
               revolutions=inputs.revolutions, harmonics=harmonics, wear_wheels=wear_wheels)


def start_state(inputs: KernelInputs, settled: SettledState, oor_amp=None, oor_order=None,
                harmonics=None) -> tuple[np.ndarray, np.ndarray]:
    """Where a recording run starts: the settled state, plus for ``solver.unit_start: linear``
    the linear steady response to the run's OOR at the instant its rolling angles are 0
    (``linear.response.periodic_start``, with the linear model the settling kept)."""
    if not inputs.linear_start:
        return settled.q, settled.v
    parts = [np.zeros((4, 0))] * 3
    if oor_amp is not None:
        parts = [np.hstack([p, np.asarray(x, dtype=float).reshape(4, 1)])
                 for p, x in zip(parts, (oor_amp, oor_order, np.zeros(4)))]
    if harmonics is not None:
        parts = [np.hstack([p, np.asarray(h, dtype=float)]) for p, h in zip(parts, harmonics)]
    if not np.any(parts[0]):
        return settled.q, settled.v
    dq, dv = periodic_start(settled.response_model(), *parts)
    return settled.q + dq, settled.v + dv


def spectrum_run(case: CaseModel | dict, settled: SettledState, amplitudes_m, orders, phases_rad) -> RunOutput:
    """The recording run with an arbitrary OOR on the wheels: (4, m) amplitudes (m), orders
    and phases (rad), Δr_w(β) = Σ_k A_wk cos(θ_wk β + φ_wk). One harmonic of phase 0 on one
    wheel reproduces that order's ETC unit bit for bit (tests/simulation/test_oor_kernel.py)."""
    inputs = settled.inputs(case)
    harmonics = tuple(np.ascontiguousarray(np.atleast_2d(a), dtype=np.float64) for a in (amplitudes_m, orders, phases_rad))
    return recording_run(inputs, settled, harmonics=harmonics)


def oor_wear(case: CaseModel | dict, settled: SettledState, amplitudes_m, orders,
             transient: float | None = None) -> tuple[np.ndarray, RunOutput]:
    """Wear per revolution of every wheel (4, n_bins), OOR run minus baseline, for OOR of the
    given (4,) amplitudes (m) and orders on the wheels at once (e.g. for superposition).
    ``transient`` (s): a longer wait before recording than ``solver.transient_s``; the
    baseline's own window is the same in every case (no OOR, a steady state)."""
    inputs = settled.inputs(case)
    out = recording_run(inputs, settled, np.asarray(amplitudes_m, dtype=float),
                        np.asarray(orders, dtype=float), transient)
    return out.wear_per_revolution() - settled.baseline_wear, out


def transient_for(inputs: KernelInputs, settled: SettledState, wheel: int, order: float) -> float:
    """The transient (s) of a unit: ``solver.transient_s``; starting at rest, longer where a
    lightly damped in-curve mode lies near the excitation frequency θ Ω_w / 2π
    (``linear.transient``). Starting on the linear response, switching the OOR on excites
    no free vibration to wait for (``solver.unit_start``)."""
    if inputs.linear_start:
        return inputs.transient_s
    rate = inputs.params.spin_rate + float(inputs.spin_row[wheel] @ settled.v)
    f = order * rate / (2 * np.pi)
    return unit_transient_s(f, settled.mode_frequency_hz, settled.mode_growth_1ps,
                            inputs.transient_s, 0.5 * inputs.transient_s)


@dataclass(eq=False)
class OrderRun:
    """One order's OOR run, before the baseline is subtracted."""

    order: int
    transient_s: float
    wall_time_s: float
    out: RunOutput


@dataclass(eq=False)
class UnitRuns:
    """What ``unit_runs`` returns: the OOR runs of a unit (time domain) with what their rows
    need of the case (so that the store owner makes them without building the model), or
    its finished rows (``solver.method: linear``, which needs no baseline)."""

    wheel: str
    runs: list[OrderRun] = field(default_factory=list)
    amplitude_m: float = 0.0
    speed_mps: float = 0.0
    time_step_s: float = 0.0
    n_bins: int = 0
    rows: pd.DataFrame | None = None


def unit_wear_wheels(case: CaseModel, wheel: str) -> np.ndarray:
    """(4,) booleans: the wheels whose wear a unit on the excited ``wheel`` evaluates
    (``solver.wear_wheels``). ``excited``: that wheel, and on a solid axle also the other
    wheel of its wheelset, whose wear the coupled ETC takes (``etc.coupled``); ``all``: every
    wheel."""
    if case.solver.wear_wheels == "all":
        return np.ones(4, dtype=bool)
    names = {wheel}
    if case.vehicle.wheelset == "solid":
        names.add(wheelset_partner(wheel))
    return np.array([name in names for name in WHEELS])


@threadpool_limits.wrap(limits=1)
def unit_runs(case: CaseModel | dict, settled: SettledState, wheel: str, orders) -> UnitRuns:
    """The OOR runs of ``orders`` on the excited ``wheel`` from the settled state; they need
    neither the baseline nor each other (``unit_rows`` makes the rows)."""
    case = CaseModel.from_resolved(case)
    inputs = settled.inputs(case)
    if is_linear(case):
        lin = linearisation_from(settled.linear, inputs.model.dof_labels)
        return UnitRuns(wheel, rows=linear_rows(lin, inputs, case, wheel, orders, settled.residual_rate))
    w_exc = WHEELS.index(wheel)
    amp = np.zeros(4)
    amp[w_exc] = float(case.excitation.amplitude_m)
    measured = unit_wear_wheels(case, wheel)
    runs = []
    for order in orders:
        t0 = time.perf_counter()
        transient = transient_for(inputs, settled, w_exc, float(order))
        out = recording_run(inputs, settled, amp, np.full(4, float(order)), transient, wear_wheels=measured)
        runs.append(OrderRun(int(order), transient, time.perf_counter() - t0, out))
    return UnitRuns(wheel, runs, amplitude_m=float(case.excitation.amplitude_m),
                    speed_mps=float(inputs.params.speed), time_step_s=inputs.dt, n_bins=inputs.n_bins)
