"""The settled curving state of a case and the work units that run OOR orders from it.

    settled = settle_case(case)                       # once per case
    rows = run_unit(case, settled, "front_outer", [1, 2, 3])

``settle_case`` finds the steady curving state without OOR (a static estimate, dynamic
relaxation, Newton's method on the steady-state equations, a check in the true dynamics)
and runs the baseline (no OOR) from it; ``run_unit`` runs, for each order,
the same recording window with the OOR ``A0 cos(θβ)`` on the excited wheel and returns the
circumferential wear of every wheel minus the baseline (docs/design.md §2: subtracting the
baseline removes transients and numerical noise that the OOR does not cause).

The study runner splits both in two so that the baseline runs in parallel with the OOR
runs (neither needs the other; only the rows need both):

    state = settle_case(case, baseline=False)         # the curving state only
    settled = run_baseline(case, state)                # + the baseline: what settle_case returns
    runs = unit_runs(case, state, "front_outer", [1])  # the OOR runs, from the state alone
    rows = unit_rows(case, settled, runs)              # == run_unit(case, settled, ...), bit for bit
"""

from __future__ import annotations

import dataclasses
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd
from threadpoolctl import threadpool_limits  # one BLAS thread: same bits in every process (below)

from tramwear_cli.contact.hertz import hertz_from_force_kernel
from tramwear_cli.etc import harmonic_deviation
from tramwear_cli.scenario.schema import CaseModel
from tramwear_cli.simulation import layout as L
from tramwear_cli.simulation.kernel import MAX_PATCHES, N_SEARCH_FIELDS, F_A, F_B, search_contact_kernel
from tramwear_cli.simulation.runs import RunOutput, recording_steps, run
from tramwear_cli.simulation.setup import WHEEL_NAMES, KernelInputs, kernel_inputs
from tramwear_cli.simulation.stability import eigenvalues, growth_rate, is_stable, linearise, stability_limit
from tramwear_cli.linear.transient import transient_s as unit_transient_s
from tramwear_cli.linear.jacobian import PatchMismatch, linearise_state
from tramwear_cli.linear.units import case_arrays, is_linear, linear_rows, linearisation_from
from tramwear_cli.simulation.steady import steady_state

SETTLE_EXTRA_DAMPING_1PS = 10.0
"""Mass-proportional damping (1/s) added to every bounded coordinate during the dynamic
relaxation towards the curving state (it damps the ≈1 Hz car-body modes)."""

RELAXATION_S = 0.3
"""Dynamic relaxation before Newton's method on the steady-state equations
(``simulation.steady``) finds the steady state itself; ``solver.settle_s`` then runs the true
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


@dataclass(eq=False)
class SettledState:
    """Steady curving state of one case and its no-OOR baseline over the recording window
    (``baseline_wear`` and ``baseline_stats`` are None until ``run_baseline`` has run)."""

    case_id: str
    q: np.ndarray
    v: np.ndarray
    baseline_wear: np.ndarray | None   # (4, n_bins) wear per revolution (m)
    baseline_stats: np.ndarray | None  # (4, S_SIZE)
    patches: np.ndarray            # (4, MAX_PATCHES, K_SIZE) contact of the settled state
    n_patches: np.ndarray          # (4,)
    residual_rate: float           # largest |rate| of a bounded coordinate at the end of settling
    wall_time_s: float
    mode_frequency_hz: np.ndarray = field(default_factory=lambda: np.zeros(0))  # in-curve modes
    mode_growth_1ps: np.ndarray = field(default_factory=lambda: np.zeros(0))    # (linear.modes)
    linear: dict = field(default_factory=dict)   # solver.method linear: ``linear.units.case_arrays``
    info: dict = field(default_factory=dict)

    def save(self, path: Path) -> None:
        if self.baseline_wear is None:
            raise ValueError(f"settled state of case {self.case_id}: no baseline yet (run_baseline)")
        path = Path(path)
        tmp = path.with_name(path.name + ".tmp.npz")
        np.savez(tmp, case_id=np.array(self.case_id), q=self.q, v=self.v,
                 baseline_wear=self.baseline_wear, baseline_stats=self.baseline_stats,
                 patches=self.patches, n_patches=self.n_patches,
                 residual_rate=np.array(self.residual_rate), wall_time_s=np.array(self.wall_time_s),
                 mode_frequency_hz=self.mode_frequency_hz, mode_growth_1ps=self.mode_growth_1ps,
                 **{f"linear.{k}": a for k, a in self.linear.items()})
        tmp.replace(path)

    @classmethod
    def load(cls, path: Path) -> "SettledState":
        with np.load(Path(path)) as d:
            return cls(case_id=str(d["case_id"]), q=d["q"], v=d["v"],
                       baseline_wear=d["baseline_wear"], baseline_stats=d["baseline_stats"],
                       patches=d["patches"], n_patches=d["n_patches"],
                       residual_rate=float(d["residual_rate"]), wall_time_s=float(d["wall_time_s"]),
                       mode_frequency_hz=d["mode_frequency_hz"] if "mode_frequency_hz" in d else np.zeros(0),
                       mode_growth_1ps=d["mode_growth_1ps"] if "mode_growth_1ps" in d else np.zeros(0),
                       linear={k[7:]: d[k] for k in d.files if k.startswith("linear.")})


def static_estimate(inputs: KernelInputs) -> np.ndarray:
    """Linear static estimate of the loaded state: K q = f_const with every rim held by
    penalty springs at its rail — vertically by the secant Hertz stiffness at the static wheel
    load (so the rims start at the static penetration) and laterally, softly, at the rail's
    position. It places the sprung masses near their curving equilibrium before the dynamic
    relaxation and Newton's method resolve the wheel–rail part."""
    model = inputs.model
    st = inputs.structure
    out = np.zeros((MAX_PATCHES, N_SEARCH_FIELDS))
    par = inputs.par
    k_found = search_contact_kernel(*inputs.tables.kernel_args(), inputs.tables.r0,
                                    0.0, -1.0e-5, 0.0, 0.0, 0.0, out)
    if k_found < 1:
        raise SimulationFailure("no tread contact found for the centred wheel: check the wheel and rail profiles")
    pen, _, _, _ = hertz_from_force_kernel(out[0, F_A], out[0, F_B], model.wheel_static_load, par[L.P_E_STAR])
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
def settle_case(case: CaseModel | dict, baseline: bool = True) -> SettledState:
    """Settled curving state and no-OOR baseline of a case (computed once per case). ``case``:
    a validated case or a resolved case dict (``Case.to_dict()``, as the executor hands it to
    the workers; its ``case_id`` is kept). ``baseline`` False: the state without the
    baseline run (``run_baseline`` adds it)."""
    t0 = time.perf_counter()
    try:
        inputs = kernel_inputs(case)
    except (KeyError, ValueError) as exc:
        raise SimulationFailure(f"case could not be set up: {exc}") from exc
    q, v, steady = steady_curving_state(inputs)
    lin = None
    if is_linear(case):   # one linearisation for the stability check and the ETC
        try:
            lin = linearise_state(inputs, q, v)
        except PatchMismatch as exc:
            raise SimulationFailure(f"linearisation: {exc}; use solver.method: time") from exc
    mode_f, mode_sigma = _check_stability(inputs, q, v, steady, None if lin is None else (lin.A_q, lin.A_v))
    n_dynamic = max(1, int(round(inputs.settle_s / inputs.dt)))
    settled = run(inputs, q, v, n_dynamic)
    _check(settled, "settling")
    residual = float(np.max(np.abs(settled.v[inputs.structure.bounded != 0.0])))
    state = SettledState(
        case_id=str(case.get("case_id", "")) if isinstance(case, dict) else "", q=settled.q, v=settled.v,
        baseline_wear=None, baseline_stats=None,
        patches=settled.patches, n_patches=settled.n_patches, residual_rate=residual,
        wall_time_s=time.perf_counter() - t0, mode_frequency_hz=mode_f, mode_growth_1ps=mode_sigma,
        linear=case_arrays(lin, case, inputs) if lin is not None else {})
    return run_baseline(case, state) if baseline else state


@threadpool_limits.wrap(limits=1)
def run_baseline(case: CaseModel | dict, state: SettledState) -> SettledState:
    """``state`` (from ``settle_case(case, baseline=False)``) with its no-OOR baseline: the
    recording run from the settled state (zeros for ``solver.method: linear``, whose rows
    come from the linearisation instead). Its wall time is added to the state's."""
    t0 = time.perf_counter()
    inputs = kernel_inputs(case)
    if is_linear(case):
        wear, stats = np.zeros((4, inputs.n_bins)), np.zeros((4, L.S_SIZE))
    else:
        baseline = _recording_run(inputs, state.q, state.v)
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
                     jacobians: tuple[np.ndarray, np.ndarray] | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Fail the case if its state is dynamically unstable (a mode growing by more than a
    factor e over settling and one unit's run), or if the time step is beyond the explicit
    integrator's stability limit there (``simulation.stability``): past the limit the run
    would not blow up but carry a numerical limit cycle into the wear. ``steady``: Newton's
    method reached the steady state (else q, v is the relaxed state). Returns the
    frequencies (Hz) and growth rates (1/s) of the linearised system's modes (for the
    transient of each unit, ``linear.transient``). ``jacobians``: (A_q, A_v) at (q, v) if
    already computed."""
    a_q, a_v = linearise(inputs, q, v) if jacobians is None else jacobians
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
    if is_stable(a_q, a_v, inputs.dt, sigma):
        return np.abs(s) / (2 * np.pi), s.real
    limit = stability_limit(a_q, a_v, inputs.dt, sigma)
    raise SimulationFailure(
        f"solver.time_step_s = {inputs.dt:g} s is beyond this case's stability limit of "
        f"{limit:.2g} s (explicit integration of the creep forces, whose damping grows as the "
        f"speed falls); set solver.time_step_s to {0.8 * limit:.2g} s or less")


def _check(out: RunOutput, stage: str) -> None:
    if not out.ok:
        raise SimulationFailure(f"{stage}: {out.reason}")


def _recording_run(inputs: KernelInputs, q, v, oor_amp=None, oor_order=None,
                   transient: float | None = None, harmonics=None) -> RunOutput:
    """Transient (with the OOR ramped in over the first half of ``solver.transient_s``),
    then the recording window. ``oor_amp``, ``oor_order``: (4,) amplitude (m) and order of
    the OOR of each wheel; ``harmonics``: (amplitudes, orders, phases), each (4, m), of an
    arbitrary OOR per wheel; ``transient``: its length (s), default ``solver.transient_s``."""
    n_transient = int(round((inputs.transient_s if transient is None else transient) / inputs.dt))
    n_record = recording_steps(inputs, inputs.revolutions)
    return run(inputs, q, v, n_transient + n_record, oor_amp=oor_amp, oor_order=oor_order,
               ramp_s=0.5 * inputs.transient_s, record_from_step=n_transient,
               revolutions=inputs.revolutions, harmonics=harmonics)


def spectrum_run(case: CaseModel | dict, settled: SettledState, amplitudes_m, orders, phases_rad) -> RunOutput:
    """The recording run with an arbitrary OOR on the wheels: (4, m) amplitudes (m), orders
    and phases (rad), Δr_w(β) = Σ_k A_wk cos(θ_wk β + φ_wk). One harmonic of phase 0 on one
    wheel reproduces that order's ETC unit bit for bit (tests/test_oor_kernel.py)."""
    inputs = kernel_inputs(case)
    harmonics = tuple(np.ascontiguousarray(np.atleast_2d(a), dtype=np.float64) for a in (amplitudes_m, orders, phases_rad))
    return _recording_run(inputs, settled.q, settled.v, harmonics=harmonics)


def spectrum_simulator(case: CaseModel | dict, settled: SettledState):
    """``tramwear evolve``'s simulation of one step: the wear per revolution of every wheel
    with the current OOR on the wheels (``evolve.loop.Simulate``)."""
    from tramwear_cli.evolve.loop import StepWear

    case = CaseModel.from_resolved(case)

    def simulate(amplitudes_m, orders, phases_rad) -> StepWear:
        out = spectrum_run(case, settled, amplitudes_m, orders, phases_rad)
        radius = np.array([_stat_values(out.stats[w])["rolling_radius_m"] for w in range(4)])
        return StepWear(out.wear_per_revolution(), np.nan_to_num(radius), ok=out.ok, reason=out.reason)

    return simulate


def oor_wear(case: CaseModel | dict, settled: SettledState, amplitudes_m, orders,
             transient: float | None = None) -> tuple[np.ndarray, RunOutput]:
    """Wear per revolution of every wheel (4, n_bins), OOR run minus baseline, for OOR of the
    given (4,) amplitudes (m) and orders on the wheels at once (e.g. for superposition).
    ``transient`` (s): a longer wait before recording than ``solver.transient_s``; the
    baseline's own window is the same in every case (no OOR, a steady state)."""
    inputs = kernel_inputs(case)
    out = _recording_run(inputs, settled.q, settled.v, np.asarray(amplitudes_m, dtype=float),
                         np.asarray(orders, dtype=float), transient)
    return out.wear_per_revolution() - settled.baseline_wear, out


def transient_for(inputs: KernelInputs, settled: SettledState, wheel: int, order: float) -> float:
    """The transient (s) of a unit: ``solver.transient_s``, longer where a lightly damped
    in-curve mode lies near the excitation frequency θ Ω_w / 2π (``linear.transient``)."""
    rate = inputs.par[L.P_SPIN_RATE] + float(inputs.spin_row[wheel] @ settled.v)
    f = order * rate / (2 * np.pi)
    return unit_transient_s(f, settled.mode_frequency_hz, settled.mode_growth_1ps,
                            inputs.transient_s, 0.5 * inputs.transient_s)


LINEAR_FORCE_BAND = 0.10
"""Largest relative excursion of the excited wheel's normal force from its no-OOR mean for
which a unit counts as linear. Hertz's law N ∝ δ^{3/2} gives N/N0 = 1 + (3/2)x + (3/8)x² + …
for a relative approach change x, so the quadratic term is (1/6)(ΔN/N0) of the linear one:
≤ 1.7 % at the band's edge. At 1 µm on r60 the excursion is ≤ 1.3 % (order 26, inner wheel)."""


def linear_validity(stats: np.ndarray, baseline_stats: np.ndarray, excited: int) -> str:
    """Why a unit's response is not linear in its OOR ("" when it is): a wheel that lost
    contact during the recording, or an excited wheel whose normal force left
    ``LINEAR_FORCE_BAND`` around its no-OOR mean."""
    for w, name in enumerate(WHEEL_NAMES):
        st = _stat_values(stats[w])
        if not (st["normal_force_min_n"] > 0.0):
            return (f"{name} lost contact during the recording (normal force down to 0 N, "
                    f"{st['patches_mean']:.2f} patches on average)")
    st = _stat_values(stats[excited])
    mean0 = _stat_values(baseline_stats[excited])["normal_force_mean_n"]
    excursion = max(mean0 - st["normal_force_min_n"], st["normal_force_max_n"] - mean0) / mean0
    if excursion > LINEAR_FORCE_BAND:
        return (f"normal force of {WHEEL_NAMES[excited]} ranged {st['normal_force_min_n']:.0f}-"
                f"{st['normal_force_max_n']:.0f} N, beyond ±{LINEAR_FORCE_BAND:.0%} of its mean "
                f"{mean0:.0f} N without OOR: the response is not linear in the OOR")
    return ""


STAT_COLUMNS = ("normal_force_mean_n", "normal_force_min_n", "normal_force_max_n",
                "creepage_x_mean", "creepage_y_mean", "spin_mean_1pm", "patches_mean",
                "patches_max")


def _stat_values(st: np.ndarray) -> dict:
    c = st[L.S_COUNT]
    if c <= 0:
        return {name: float("nan") for name in STAT_COLUMNS} | {"rolling_radius_m": float("nan")}
    return {
        "normal_force_mean_n": st[L.S_N_SUM] / c,
        "normal_force_min_n": st[L.S_N_MIN],
        "normal_force_max_n": st[L.S_N_MAX],
        "creepage_x_mean": st[L.S_XI_X_SUM] / c,
        "creepage_y_mean": st[L.S_XI_Y_SUM] / c,
        "spin_mean_1pm": st[L.S_PHI_SUM] / c,
        "patches_mean": st[L.S_PATCH_SUM] / c,
        "patches_max": st[L.S_PATCH_MAX],
        "rolling_radius_m": st[L.S_RADIUS_SUM] / c,
    }


def run_unit(case: CaseModel | dict, settled: SettledState, wheel: str, orders) -> pd.DataFrame:
    """OOR runs of ``orders`` on the excited ``wheel``; one row per (order, measured wheel).
    With ``solver.method: linear`` the rows come from the case's linearisation instead."""
    return unit_rows(case, settled, unit_runs(case, settled, wheel, orders))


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


@threadpool_limits.wrap(limits=1)
def unit_runs(case: CaseModel | dict, settled: SettledState, wheel: str, orders) -> UnitRuns:
    """The OOR runs of ``orders`` on the excited ``wheel`` from the settled state; they need
    neither the baseline nor each other (``unit_rows`` makes the rows)."""
    case = CaseModel.from_resolved(case)
    inputs = kernel_inputs(case)
    if is_linear(case):
        lin = linearisation_from(settled.linear, inputs.model.dof_labels)
        return UnitRuns(wheel, rows=linear_rows(lin, inputs, case, wheel, orders, settled.residual_rate))
    w_exc = WHEEL_NAMES.index(wheel)
    amp = np.zeros(4)
    amp[w_exc] = float(case.excitation.amplitude_m)
    runs = []
    for order in orders:
        t0 = time.perf_counter()
        transient = transient_for(inputs, settled, w_exc, float(order))
        out = _recording_run(inputs, settled.q, settled.v, amp, np.full(4, float(order)), transient)
        runs.append(OrderRun(int(order), transient, time.perf_counter() - t0, out))
    return UnitRuns(wheel, runs, amplitude_m=float(case.excitation.amplitude_m),
                    speed_mps=float(inputs.par[L.P_SPEED]), time_step_s=inputs.dt, n_bins=inputs.n_bins)


def unit_rows(case: CaseModel | dict, settled: SettledState, runs: UnitRuns) -> pd.DataFrame:
    """The rows of a unit: each OOR run's wear minus the baseline of ``settled`` (which
    ``run_baseline`` has completed), its statistics and whether it stayed linear."""
    if runs.rows is not None:
        return runs.rows
    wheel = runs.wheel
    w_exc = WHEEL_NAMES.index(wheel)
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
        for w, name in enumerate(WHEEL_NAMES):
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
            row.update(_stat_values(out.stats[w]))
            row.update({"revolutions": float(out.revolutions[w]), "time_step_s": dt,
                        "settle_residual_rate": settled.residual_rate, "transient_s": run_.transient_s,
                        "sim_time_s": sim_time, "wall_time_s": run_.wall_time_s, "method": "time"})
            rows.append(row)
    return pd.DataFrame(rows)


def warm_up(case: dict) -> None:
    """Load (or compile) the kernels a work unit uses and build the case's inputs, so that a
    new worker's first task runs at full speed (the runner calls it once per worker)."""
    inputs = kernel_inputs(case)
    q = static_estimate(inputs)
    run(inputs, q, np.zeros_like(q), 2)
