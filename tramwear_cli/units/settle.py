"""Settling a case: its steady curving state without OOR and the no-OOR baseline.

``settle_case`` finds the steady curving state (a static estimate, dynamic relaxation,
Newton's method on the steady-state equations, a check in the true dynamics), checks that
it is dynamically stable and within the integrator's step limit (``linear.stability``),
linearises it once for ``solver.method: linear`` (``units.linear``) and runs the baseline
from it (``run_baseline``, a recording run without OOR: ``units.recipes``).
For ``solver.unit_start: linear`` the stability check's linearisation keeps what the
harmonic response needs (``SettledState.response``), from which every OOR run starts
(``units.recipes``). ``SimulationFailure`` is the work functions' error: a case or unit that
cannot be simulated.
"""

from __future__ import annotations

import dataclasses
import time

import numpy as np
from threadpoolctl import threadpool_limits  # one BLAS thread: same bits in every process (below)

from tramwear_cli.contact.hertz import hertz_from_force_kernel
from tramwear_cli.linear.jacobian import PatchMismatch, linearise_state
from tramwear_cli.linear.stability import (auto_time_step, auto_time_step_cap, contact_velocity_block,
                                           contact_velocity_part, eigenvalues, growth_rate, is_stable, linearise,
                                           stability_limit)
from tramwear_cli.scenario.schema import CaseModel
from tramwear_cli.simulation import layout as L
from tramwear_cli.simulation.kernel import MAX_PATCHES, N_SEARCH_FIELDS, F_A, F_B, search_contact_kernel
from tramwear_cli.simulation.runs import RunOutput, recording_steps, run
from tramwear_cli.simulation.setup import KernelInputs, kernel_inputs
from tramwear_cli.linear.steady import steady_state
from tramwear_cli.units.linear import case_arrays, is_linear
from tramwear_cli.units.recipes import recording_run
from tramwear_cli.units.state import RESPONSE_ARRAYS, SettledState

SETTLE_EXTRA_DAMPING_1PS = 10.0
"""Mass-proportional damping (1/s) added to every bounded coordinate during the dynamic
relaxation towards the curving state (it damps the ≈1 Hz car-body modes)."""

RELAXATION_S = 0.3
"""Dynamic relaxation before Newton's method on the steady-state equations
(``linear.steady``) finds the steady state itself; ``solver.settle_s`` then runs the true
dynamics from it (a check that the state is steady, and decay of what Newton left)."""

NEWTON_ATTEMPTS = 16
"""Newton attempts with ``RELAXATION_S / 3`` of further relaxation between them: its basin is
limited by contact patches that appear or vanish nearby."""

SLOW_RELAXATION_CHUNKS = 16
SLOW_RELAXATION_CHUNK_S = 0.6
"""If those fail, relaxation goes on in ``SLOW_RELAXATION_CHUNKS`` chunks of
``SLOW_RELAXATION_CHUNK_S`` (9.6 s more), with a Newton attempt after each. A slow mode can still be far
from rest: on the solid axle at R = 60 m (presumably because saturated longitudinal creep
restrains the wheelsets' yaw only weakly) the bogie and car-body yaw creep towards the
state with a time constant of ≈ 1 s under the added damping, the car body 15 mrad from the
static estimate, and Newton's method converges only after ≈ 6 s."""

STEADY_RESIDUAL_TOL = 1.0e-3
"""Largest acceleration (m/s², rad/s²) of a Newton result accepted as the steady state."""


class SimulationFailure(Exception):
    """A case or unit that cannot be simulated; the message is the reason recorded."""


def static_estimate(inputs: KernelInputs) -> np.ndarray:
    """Linear static estimate of the loaded state: K q = f_const with every rim held by
    penalty springs at its rail — vertically by the secant Hertz stiffness at the static wheel
    load (so the rims start at the static penetration) and laterally, softly, at the rail's
    position. It places the sprung masses near their curving equilibrium before the dynamic
    relaxation and Newton's method resolve the wheel–rail part."""
    model = inputs.model
    st = inputs.structure
    out = np.zeros((MAX_PATCHES, N_SEARCH_FIELDS))
    k_found = search_contact_kernel(*inputs.tables.kernel_args(), inputs.tables.r0,
                                    0.0, -1.0e-5, 0.0, 0.0, 0.0, out)
    if k_found < 1:
        raise SimulationFailure("no tread contact found for the centred wheel: check the wheel and rail profiles")
    pen, _, _, _ = hertz_from_force_kernel(out[0, F_A], out[0, F_B], model.wheel_static_load, inputs.params.e_star)
    k_vertical = model.wheel_static_load / pen
    K = model.K.copy()
    f = model.f_const.copy()
    for w in range(4):
        T = st.rim_map[w]
        k = np.array([1.0e7, 1.0e7, k_vertical, 0.0, 0.0, 0.0])
        anchor = np.array([0.0, st.rail_dy[w], -pen, 0.0, 0.0, 0.0])
        K += T.T @ (k[:, None] * T)
        f += T.T @ (k * anchor)
    free = st.bounded == 0.0
    K[free, free] += 1.0  # pin the free spin angles (they carry no static load)
    return np.linalg.solve(K, f)


# settle_case and run_unit use one BLAS thread: a multi-threaded BLAS rounds the settling's large
# solves (Newton, Jacobians; 174 coordinates with the rubber's Maxwell arms) differently, so a case
# settled in the main process (jobs 1, or the first case while the pool starts) differed in its last
# bits from one settled in a single-threaded worker (Dask's); parallelism is across work units.
@threadpool_limits.wrap(limits=1)
def settle_case(case: CaseModel | dict, baseline: bool = True, curves: bool = True) -> SettledState:
    """Settled curving state and no-OOR baseline of a case (computed once per case). ``case``:
    a validated case or a resolved case dict (``Case.to_dict()``, as the executor hands it to
    the workers; its ``case_id`` is kept). ``baseline`` False: the state without the
    baseline run (``run_baseline`` adds it). ``curves`` False: a linear case without its fine
    E(f) curves (half of its settling time at r60; the units need only the linearisation:
    ``tramwear route``)."""
    t0 = time.perf_counter()
    try:
        inputs = kernel_inputs(case)
    except (KeyError, ValueError) as exc:
        raise SimulationFailure(f"case could not be set up: {exc}") from exc
    q, v, steady = steady_curving_state(inputs)
    lin = start = None
    if is_linear(case):   # one linearisation for the stability check and the ETC
        try:
            lin = linearise_state(inputs, q, v)
        except PatchMismatch as exc:
            raise SimulationFailure(f"linearisation: {exc}; use solver.method: time") from exc
    elif inputs.linear_start:   # the stability check's, with what the OOR runs start from
        start = linearise_state(inputs, q, v, with_outputs=False, oor_inputs=True)
    jacobians = lin if lin is not None else start
    mode_f, mode_sigma, dt, block = _check_stability(inputs, q, v, steady,
                                                     None if jacobians is None else (jacobians.A_q, jacobians.A_v))
    inputs = inputs.at_time_step(dt).with_contact_velocity_block(*block)
    n_dynamic = max(1, int(round(inputs.settle_s / inputs.dt)))
    settled = run(inputs, q, v, n_dynamic)
    _check(settled, "settling")
    residual = float(np.max(np.abs(settled.v[inputs.structure.bounded != 0.0])))
    state = SettledState(
        case_id=str(case.get("case_id", "")) if isinstance(case, dict) else "", q=settled.q, v=settled.v,
        baseline_wear=None, baseline_stats=None,
        patches=settled.patches, n_patches=settled.n_patches, residual_rate=residual,
        wall_time_s=time.perf_counter() - t0, mode_frequency_hz=mode_f, mode_growth_1ps=mode_sigma,
        linear=case_arrays(lin, case, inputs, curves=curves) if lin is not None else {}, time_step_s=inputs.dt,
        contact_velocity=block if inputs.implicit_contact else None,
        response={} if start is None else {name: np.asarray(getattr(start, name)) for name in RESPONSE_ARRAYS})
    return run_baseline(case, state) if baseline else state


@threadpool_limits.wrap(limits=1)
def run_baseline(case: CaseModel | dict, state: SettledState) -> SettledState:
    """``state`` (from ``settle_case(case, baseline=False)``) with its no-OOR baseline: the
    recording run from the settled state (zeros for ``solver.method: linear``, whose rows
    come from the linearisation instead). Its wall time is added to the state's."""
    t0 = time.perf_counter()
    inputs = state.inputs(case)
    if is_linear(case):
        wear, stats = np.zeros((4, inputs.n_bins)), np.zeros((4, L.S_SIZE))
    else:
        baseline = recording_run(inputs, state)
        _check(baseline, "baseline run")
        wear, stats = baseline.wear_per_revolution(), baseline.stats
    return dataclasses.replace(state, baseline_wear=wear, baseline_stats=stats,
                               wall_time_s=state.wall_time_s + time.perf_counter() - t0)


def steady_curving_state(inputs: KernelInputs) -> tuple[np.ndarray, np.ndarray, bool]:
    """``(q, v, steady)``: the steady curving state without OOR (a static estimate, dynamic
    relaxation, Newton's method on the steady-state equations); ``steady`` False if Newton's
    method did not converge (q, v is then the relaxed state). No stability check."""
    q0 = static_estimate(inputs)
    damping = SETTLE_EXTRA_DAMPING_1PS * inputs.structure.bounded
    n_relax = max(1, int(round(RELAXATION_S / inputs.dt)))
    state = run(inputs, q0, np.zeros_like(q0), n_relax, extra_damping=damping)
    _check(state, "settling (dynamic relaxation)")
    n_slow = max(1, int(round(SLOW_RELAXATION_CHUNK_S / inputs.dt)))
    chunks = [n_relax // 3 + 1] * NEWTON_ATTEMPTS + [n_slow] * SLOW_RELAXATION_CHUNKS
    for n_more in chunks:
        q_try, v_try, newton_residual = steady_state(inputs, state.q, state.v)
        if newton_residual < STEADY_RESIDUAL_TOL:
            return q_try, v_try, True
        # Relax further and try again; without success keep the relaxed state.
        state = run(inputs, state.q, state.v, n_more, extra_damping=damping)
        _check(state, "settling (dynamic relaxation)")
    return state.q, state.v, False


def _check_stability(inputs: KernelInputs, q: np.ndarray, v: np.ndarray, steady: bool,
                     jacobians: tuple[np.ndarray, np.ndarray] | None = None) -> tuple[np.ndarray, np.ndarray, float, tuple]:
    """Fail the case if its state is dynamically unstable (a mode growing by more than a
    factor e over settling and one unit's run), or if the time step is beyond the
    integrator's stability limit there (``linear.stability``): past the limit the run
    would not blow up but carry a numerical limit cycle into the wear. ``steady``: Newton's
    method reached the steady state (else q, v is the relaxed state). Returns the
    frequencies (Hz) and growth rates (1/s) of the linearised system's modes (for the
    transient of each unit, ``linear.transient``) and the case's time step (s): the given
    one, or for ``solver.time_step_s: auto`` the one chosen from the limit here
    (``linear.stability.auto_time_step``), and the contact's velocity Jacobian there as
    ``(rows, cols, block)`` (``linear.stability.contact_velocity_block``), which the
    integrator takes implicitly with ``solver.contact_damping: implicit`` and the limit then
    accounts for. ``jacobians``: (A_q, A_v) at (q, v) if already computed."""
    a_q, a_v = linearise(inputs, q, v) if jacobians is None else jacobians
    a_c = contact_velocity_part(a_v, inputs.structure.AC)
    block = contact_velocity_block(a_c)
    if not inputs.implicit_contact:
        a_c = None
    s = eigenvalues(a_q, a_v)
    sigma, freq = growth_rate(a_q, a_v, s)
    s = s[s.imag > 0]
    run_time = inputs.settle_s + inputs.transient_s + recording_steps(inputs, inputs.revolutions) * inputs.dt
    if sigma * run_time > 1.0:
        where = ("the steady curving state is dynamically unstable" if steady else
                 "no steady curving state found (Newton's method did not converge) and the relaxed "
                 "state is dynamically unstable")
        raise SimulationFailure(
            f"{where}: a {freq:.0f} Hz mode grows at {sigma:.3g} 1/s (self-excited vibration); the "
            f"ETC needs a stable state to linearise about")
    modes = np.abs(s) / (2 * np.pi), s.real
    if inputs.auto_time_step:
        try:
            longest = auto_time_step_cap(float(inputs.params.speed), inputs.wear_sample_mm, inputs.auto_time_step_max_s)
            return (*modes, auto_time_step(a_q, a_v, sigma, longest=longest, a_c=a_c), block)
        except ValueError as exc:   # no step is stable at this state
            raise SimulationFailure(f"solver.time_step_s = auto: {exc}") from exc
    if is_stable(a_q, a_v, inputs.dt, sigma, a_c):
        return (*modes, inputs.dt, block)
    limit = stability_limit(a_q, a_v, inputs.dt, sigma, a_c=a_c)
    how = ("the contact forces' velocity dependence taken implicitly" if inputs.implicit_contact else
           "explicit integration of the creep forces, whose damping grows as the speed falls")
    raise SimulationFailure(
        f"solver.time_step_s = {inputs.dt:g} s is beyond this case's stability limit of "
        f"{limit:.2g} s ({how}); set solver.time_step_s to {0.8 * limit:.2g} s or less, or to auto")


def _check(out: RunOutput, stage: str) -> None:
    if not out.ok:
        raise SimulationFailure(f"{stage}: {out.reason}")
