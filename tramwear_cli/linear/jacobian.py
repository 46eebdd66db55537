"""Linearisation of the full nonlinear model at a settled curving state.

At the state (q0, v0) the accelerations a(q, v, r) and the patch outputs y(q, v, r) of the
time-domain model (``linear.evaluate``: multi-point contact, Hertz, FASTSIM/Polach in
saturation with falling friction, KTH wear) are expanded to first order in the deviations
of q, v and the radius deviations r_k imposed at the contact patches k and their rates:

    δa = A_q δq + A_v δv + Σ_k (J_k δr_k + J'_k δṙ_k),
    δy = C_q δq + C_v δv + Σ_k (G_k δr_k + G'_k δṙ_k).

``y`` holds, for every patch of the settled state (``PATCH_OUTPUTS``), the normal force,
creepages, spin, wear depth per passage, the material-angle offset of the wear position
``s = x_wear / r``, contact angle, rolling radius and the wear position x_wear itself.

Jacobians by central differences (steps ``POSITION_STEP_M`` per unit of contact-point
motion, ``VELOCITY_STEP_MPS``, ``RADIUS_STEP_M``; tests/linear/test_linear_timedomain.py halves them
and compares with a small time-domain perturbation) of the contact alone: the structure is
linear and known as matrices, and each wheel's contact depends only on its rim's (and rail
mass's) motion, so the Jacobians are those matrices plus each wheel's contact differenced
alone along the coordinates that move it (``WheelBlocks``, ``linear.wheel_wrench``; the
whole model's differences over every coordinate, ``WholeModel``, give the same to rounding
at 10 times the cost and are kept for the comparison). The OOR of wheel w reaches patch k as a
radius deviation at the patch's material angle: the kernel's ``oor_amp cos(oor_order (beta +
c_k))``, c_k = x_k / r_k, which the normal contact damping sees through its rate. A radius
deviation enters a patch only through its own penetration, radius and penetration rate, so
the response to the OOR of order θ is ``b(θ) = Σ_k (J_k + iω J'_k) e^{iθ c_k}`` exactly (to
first order). The per-patch J_k, J'_k, G_k, G'_k are found from central differences in the
OOR amplitude at a few (order, rolling angle) pairs whose phases separate the patches and
the deviation from its rate (least squares). The wear outputs of a flange-root patch are not
differentiable at such a state; ``linear.trajectory`` takes them along the motion instead.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from tramwear_cli.linear import wheel_wrench as WW
from tramwear_cli.linear.evaluate import evaluate
from tramwear_cli.simulation import layout as L
from tramwear_cli.simulation.bundles import excitation
from tramwear_cli.simulation.setup import KernelInputs

POSITION_STEP_M = 8.0e-7
VELOCITY_STEP_MPS = 8.0e-6
RADIUS_STEP_M = 8.0e-8
"""Central-difference steps (m of contact-point motion, ``position_steps``; m/s; m). Measured
at R = 60 m with all three scaled together by 1, 1.5, 2, 2.5, 3, 4, 6, 8 and 16 (the factors
of 2e-7 m, 2e-6 m/s, 2e-8 m; docs/linear.md, "Central-difference steps"). The inner wheel
(tread only, smooth) agrees within 0.25 % of max |E| from 1.5 to 16 except at 3 (0.6 %); at 1
the contact search's resolution of the contact point (about 1e-4 of its 0.25 mm sample,
≈ 2.5e-8 m) puts 1.6 % of noise on its trough. The outer wheel's root patch has a kink (its
peak pressure sits at the start of the KTH map's pressure ramp, 0.75 H), so its E at orders
40–45 falls at first order in the step, as the time domain's does in the OOR amplitude; it is
flat from 2 to 6 (within 0.6 %). The factor 4 is in that stretch and clear of the noise:
halving it changes E by 0.26 % (outer) and 0.16 % (inner) of max |E|. The velocity and radius
steps enter smooth functions (creep forces, Hertz, the contact damping)."""

STEP_HALVINGS = 3
"""How often a central-difference step is halved when a contact patch vanishes (or one
appears) under it. A patch near lift-off has a penetration of the order of the step: on
friction IV at R = 60 m the rear inner wheel's root patch carries 36 N (its neighbour tread
patch 43 kN) and vanishes under the radius step on that wheel and under 8e-7 m of contact
motion. Only the derivatives concerned get the smaller step, at most an eighth (1e-7 m of
contact motion, below the plateau of ``POSITION_STEP_M``, where the noise is ≈ 1–2 % of
max |E|)."""

PATCH_OUTPUTS = ("normal_force_n", "creepage_x", "creepage_y", "spin_1pm", "wear_depth_m",
                 "wear_angle_rad", "contact_angle_rad", "rolling_radius_m", "wear_position_m")
"""Outputs per patch; ``wear_angle_rad`` = x_wear / r, the material-angle offset at which the
patch's wear is laid (``kernel.integrate_kernel``)."""
FIELDS = (L.K_NORMAL, L.K_XI_X, L.K_XI_Y, L.K_PHI, L.K_WEAR_DEPTH, None, L.K_DELTA, L.K_RADIUS, L.K_X_WEAR)
"""The kernel's patch-record field of each output (None: the wear angle, x_wear / r)."""
N_OUT = len(PATCH_OUTPUTS)
OUT = {name: i for i, name in enumerate(PATCH_OUTPUTS)}


class PatchMismatch(RuntimeError):
    """A perturbation changed the set of contact patches (the state is at a contact transition)."""


@dataclass(eq=False)
class Linearisation:
    """The linear model at one settled state (module docstring for the symbols)."""

    q0: np.ndarray
    v0: np.ndarray
    A_q: np.ndarray                 # (n, n)
    A_v: np.ndarray                 # (n, n)
    C_q: np.ndarray                 # (m, n) m = patches × N_OUT
    C_v: np.ndarray                 # (m, n)
    J: np.ndarray                   # (n, P) acceleration per unit radius deviation at patch p
    G: np.ndarray                   # (m, P) outputs per unit radius deviation at patch p
    J_rate: np.ndarray              # (n, P) accelerations per unit rate (m/s) of that deviation
    G_rate: np.ndarray              # (m, P) outputs per unit rate of that deviation
    y0: np.ndarray                  # (m,) outputs at the state
    patch_wheel: np.ndarray         # (P,) wheel of each patch
    patch_phase: np.ndarray         # (P,) c_p = x_lead / r (rad)
    rolling_rate: np.ndarray        # (4,) dβ/dt of each rim at the state (rad/s)
    dof_labels: tuple

    @property
    def n_patches(self) -> int:
        return len(self.patch_wheel)

    def out_index(self, patch: int, name: str) -> int:
        return patch * N_OUT + OUT[name]

    def layout(self) -> list[tuple[int, int]]:
        """(wheel, index on the wheel) of each patch, as the kernel numbers them."""
        return [(int(w), int(np.sum(self.patch_wheel[:p] == w))) for p, w in enumerate(self.patch_wheel)]

    def patches_of(self, wheel: int) -> np.ndarray:
        return np.flatnonzero(self.patch_wheel == wheel)

    def input_vectors(self, wheel: int, order: float) -> tuple[np.ndarray, np.ndarray]:
        """Complex ``(b, d)``: accelerations and outputs per metre of OOR amplitude of the
        given (possibly fractional) order on ``wheel``, phase referred to the rolling angle
        (Δr = Re(e^{iθ(β + c)}))."""
        k = self.patches_of(wheel)
        phase = np.exp(1j * order * self.patch_phase[k])
        i_omega = 1j * order * self.rolling_rate[wheel]
        return ((self.J[:, k] + i_omega * self.J_rate[:, k]) @ phase,
                (self.G[:, k] + i_omega * self.G_rate[:, k]) @ phase)


def patch_outputs(patches: np.ndarray, layout: list[tuple[int, int]]) -> np.ndarray:
    """The outputs ``y`` of the patches (wheel, index) in ``layout`` from the kernel's records."""
    y = np.empty(len(layout) * N_OUT)
    for p, (w, k) in enumerate(layout):
        rec = patches[w, k]
        for i, f in enumerate(FIELDS):
            y[p * N_OUT + i] = rec[L.K_X_WEAR] / rec[L.K_RADIUS] if f is None else rec[f]
    return y


def contact_gains(inputs: KernelInputs) -> np.ndarray:
    """(n,) largest motion (m) of a contact point per unit of each coordinate: a rim's
    translation, or its roll and yaw times the arm r0 from the rim centre to the contact.
    A bridge's 2nd bending coordinate moves its rims' contacts by 22 m per unit (the camber
    at the wheel times r0); the body coordinates act through the springs only (gain 0)."""
    rim_map = inputs.structure.rim_map                     # (4, 6, n)
    translation = np.abs(rim_map[:, :3, :]).max(axis=(0, 1))
    rotation = np.abs(rim_map[:, [3, 5], :]).max(axis=(0, 1)) * float(inputs.params.r0)
    return np.maximum(translation, rotation)


def position_steps(inputs: KernelInputs) -> np.ndarray:
    """(n,) central-difference step of each coordinate: ``POSITION_STEP_M`` of contact-point
    motion (``contact_gains``), never more than ``POSITION_STEP_M`` itself. The contact
    outputs are smooth only on a scale of about a micrometre of contact motion (the root
    patch's KTH pressure ramp, docs/linear.md), so a step must be one of contact motion, not
    of the coordinate: one step of 5e-7 for all put a bridge mode's at 1.1e-5 m of contact
    motion."""
    return POSITION_STEP_M / np.maximum(contact_gains(inputs), 1.0)


def acceleration_jacobians(inputs: KernelInputs, q0: np.ndarray, v0: np.ndarray, *,
                           blocks: bool = True) -> tuple[np.ndarray, np.ndarray]:
    """``(A_q, A_v)`` alone: the linear system's matrices for modes and stability."""
    lin = linearise_state(inputs, q0, v0, with_outputs=False, blocks=blocks)
    return lin.A_q, lin.A_v


def linearise_state(inputs: KernelInputs, q0: np.ndarray, v0: np.ndarray, *,
                    with_outputs: bool = True, blocks: bool = True, oor_inputs: bool | None = None) -> Linearisation:
    """Jacobians of the accelerations and patch outputs at (q0, v0) (module docstring).
    ``with_outputs=False``: A_q, A_v only (C, G left empty, and J unless ``oor_inputs``); a
    state whose patches change under the perturbation is then accepted (the accelerations
    stay continuous). ``oor_inputs`` (default: ``with_outputs``): the accelerations' J, J'
    per unit radius deviation at each patch, which the harmonic response needs.
    ``blocks``: the structure's matrices plus each wheel's contact differenced alone along
    the coordinates that move it (:class:`WheelBlocks`, the default); False: differences of
    the whole model over every coordinate (:class:`WholeModel`, 4n evaluations; the same to
    rounding, kept for the comparison)."""
    q0 = np.asarray(q0, dtype=float)
    v0 = np.asarray(v0, dtype=float)
    acc0, patches0, counts0 = evaluate(inputs, q0, v0)
    layout = [(w, k) for w in range(4) for k in range(int(counts0[w]))]
    y0 = patch_outputs(patches0, layout) if with_outputs else np.zeros(0)
    model = (WheelBlocks if blocks else WholeModel)(inputs, q0, v0, counts0, layout, with_outputs)
    A_q, A_v, C_q, C_v = model.state_jacobians()

    patch_wheel = np.array([w for w, _ in layout], dtype=int)
    patch_phase = np.array([patches0[w, k, L.K_X_LEAD] / patches0[w, k, L.K_RADIUS] for w, k in layout])
    rolling_rate = np.asarray(inputs.params.spin_rate + inputs.spin_row @ v0, dtype=float)
    n, m, P = len(q0), len(y0), len(layout)
    J, J_rate = np.zeros((n, P)), np.zeros((n, P))
    G, G_rate = np.zeros((m, P)), np.zeros((m, P))
    for w in range(4 if (with_outputs if oor_inputs is None else oor_inputs) else 0):
        k = np.flatnonzero(patch_wheel == w)
        if len(k) == 0:
            continue
        rows_a, rows_y, weights = [], [], []
        for order, beta in _separating_samples(patch_phase[k]):
            da, dy = model.oor_difference(w, order, beta)
            rows_a.append(da)
            rows_y.append(dy)
            angle = order * (beta + patch_phase[k])
            # per unit amplitude: the deviation cos(angle) and its rate -θ Ω sin(angle), the
            # latter as the unknown Ω·(per unit rate) so that both columns are O(1)
            weights.append(np.concatenate([np.cos(angle), -order * np.sin(angle)]))
        W = np.array(weights)                       # (samples, 2 × patches of w)
        sol_a = np.linalg.lstsq(W, np.array(rows_a), rcond=None)[0]
        sol_y = np.linalg.lstsq(W, np.array(rows_y), rcond=None)[0]
        J[:, k], J_rate[:, k] = sol_a[:len(k)].T, sol_a[len(k):].T / rolling_rate[w]
        G[:, k], G_rate[:, k] = sol_y[:len(k)].T, sol_y[len(k):].T / rolling_rate[w]
    return Linearisation(q0=q0, v0=v0, A_q=A_q, A_v=A_v, C_q=C_q, C_v=C_v, J=J, G=G, J_rate=J_rate,
                         G_rate=G_rate, y0=y0, patch_wheel=patch_wheel, patch_phase=patch_phase,
                         rolling_rate=rolling_rate, dof_labels=tuple(inputs.model.dof_labels))


def _patch_check(counts: np.ndarray, counts0: np.ndarray) -> None:
    if not np.array_equal(counts, counts0):
        raise PatchMismatch(f"contact patches per wheel changed from {np.asarray(counts0).tolist()} to "
                            f"{np.asarray(counts).tolist()} under a perturbation of the state")


def _single_oor(w: int, amplitude: float, order: float) -> tuple[np.ndarray, np.ndarray]:
    """(4,) amplitudes and orders of an OOR on wheel w alone."""
    amp, orders = np.zeros(4), np.zeros(4)
    amp[w], orders[w] = amplitude, order
    return amp, orders


def wheel_block_jacobians(inputs: KernelInputs, q0: np.ndarray, v0: np.ndarray, q_steps: np.ndarray,
                          v_steps: np.ndarray, v_columns=None) -> tuple[np.ndarray, np.ndarray]:
    """``(A_q, A_v)`` at (q0, v0) by :class:`WheelBlocks` with the given steps of each
    coordinate and velocity (only the ``v_columns`` of A_v beyond −AC); a patch may appear or
    vanish under a step (the accelerations stay continuous). For Newton's method
    (``linear.steady``), whose steps are its own."""
    blocks = WheelBlocks(inputs, np.asarray(q0, dtype=float), np.asarray(v0, dtype=float), np.zeros(4, dtype=int),
                         [], with_outputs=False)
    A_q, A_v, _, _ = blocks.state_jacobians(q_steps, v_steps, v_columns)
    return A_q, A_v


class WholeModel:
    """Central differences of the whole model (``evaluate``: four wheels' contact and the
    structure) over every coordinate and velocity (4n evaluations) and over each wheel's OOR."""

    def __init__(self, inputs: KernelInputs, q0: np.ndarray, v0: np.ndarray, counts0: np.ndarray,
                 layout: list[tuple[int, int]], with_outputs: bool):
        self.inputs, self.q0, self.v0, self.counts0 = inputs, q0, v0, counts0
        self.layout, self.with_outputs = layout, with_outputs

    def _call(self, q, v, amp=None, order=None, beta=None):
        acc, patches, counts = evaluate(self.inputs, q, v, beta, amp, order)
        if not self.with_outputs:
            return acc, np.zeros(0)
        _patch_check(counts, self.counts0)
        return acc, patch_outputs(patches, self.layout)

    def state_jacobians(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """``(A_q, A_v, C_q, C_v)``."""
        q0, v0 = self.q0, self.v0
        n, m = len(q0), len(self.layout) * N_OUT if self.with_outputs else 0
        A_q, A_v = np.empty((n, n)), np.empty((n, n))
        C_q, C_v = np.empty((m, n)), np.empty((m, n))
        steps = position_steps(self.inputs)
        for j in range(n):
            unit = np.zeros(n)
            unit[j] = 1.0
            A_q[:, j], C_q[:, j] = _central_difference(lambda h: self._call(q0 + h * unit, v0), steps[j])
            A_v[:, j], C_v[:, j] = _central_difference(lambda h: self._call(q0, v0 + h * unit), VELOCITY_STEP_MPS)
        return A_q, A_v, C_q, C_v

    def oor_difference(self, w: int, order: float, beta: float) -> tuple[np.ndarray, np.ndarray]:
        """``(∂acc, ∂y)`` per unit amplitude of the OOR ``cos(order (beta + c))`` on wheel w."""
        _, orders = _single_oor(w, 0.0, order)
        betas = np.zeros(4)
        betas[w] = beta
        return _central_difference(lambda h: self._call(self.q0, self.v0, _single_oor(w, h, order)[0], orders, betas),
                                   RADIUS_STEP_M)


class WheelBlocks:
    """The Jacobians from the structure's matrices and per-wheel blocks (``linear.wheel_wrench``):

        A_q = −AK + Σ_w O_w ∂wrench_w/∂q,   A_v = −AC + Σ_w O_w ∂wrench_w/∂v,
        C_q, C_v: wheel w's patch rows from ∂y_w/∂q, ∂y_w/∂v,

    O_w the output map (wrench → accelerations). Column j of wheel w's block is the central
    difference of that wheel's contact alone along the direction ``M[:, j]`` in which
    coordinate j moves its inputs (``wheel_wrench.input_map``), with coordinate j's own step:
    the same secants as the whole model's differences (:class:`WholeModel`), whose other
    wheels and linear structure cancel in the difference. Only the ≈ 15 coordinates that move
    a wheel are differenced on it, each input state once (coordinates that move it alike, a
    bridge's and its rim's lateral, share the evaluation): about 40 evaluations of one wheel's
    contact per wheel instead of 4n of the whole model.

    Why along the coordinates and not over the 16 inputs of each wheel: at a root-contact
    state (the front outer wheel at R = 60 m) the wrench is not differentiable (the kink,
    docs/linear.md), its secants change at first order in the step, and E is sensitive to
    them: differences over each wheel's 16 inputs (rim roll and yaw at 8e-7 m / r0) moved E
    of that wheel by 1.3 % of max |E| from the coordinate-wise ones and to 2.8 % from the time
    domain instead of 1.7 %, though the contact part of every column of A_q was within 2.7 %
    of the whole model's (the translations' to rounding) and A_v within 1e-6.

    A changed patch count halves the step of that derivative alone (``_central_difference``),
    judged on the wheel differenced: a coordinate that moves two wheels keeps its step on the
    one whose patches stay (the whole model's difference halves it for both)."""

    def __init__(self, inputs: KernelInputs, q0: np.ndarray, v0: np.ndarray, counts0: np.ndarray,
                 layout: list[tuple[int, int]], with_outputs: bool):
        self.inputs, self.counts0, self.with_outputs = inputs, counts0, with_outputs
        self.n, self.m = len(q0), len(layout) * N_OUT if with_outputs else 0
        self.maps = [WW.input_map(inputs, w) for w in range(4)]
        self.outputs = [WW.output_map(inputs, w) for w in range(4)]
        self.x0 = [Mq @ q0 + Mv @ v0 for Mq, Mv in self.maps]
        self.wheel_layout = [[(w, k) for k in range(int(counts0[w]))] for w in range(4)]
        first = [next((p for p, (pw, _) in enumerate(layout) if pw == w), 0) for w in range(4)]
        self.rows = [np.arange(first[w] * N_OUT, (first[w] + int(counts0[w])) * N_OUT) if with_outputs
                     else np.zeros(0, dtype=int) for w in range(4)]
        self.no_oor = excitation(inputs.model.n_dof)
        self._memo: dict = {}

    def _call(self, w: int, x: np.ndarray, beta: float = 0.0, ex=None) -> tuple[np.ndarray, np.ndarray]:
        wrench, count = WW.wheel_contact(self.inputs, w, x, beta, self.no_oor if ex is None else ex,
                                         with_wear=self.with_outputs)
        if not self.with_outputs:
            return wrench, np.zeros(0)
        if count != int(self.counts0[w]):
            counts = np.array(self.counts0)
            counts[w] = count
            _patch_check(counts, self.counts0)
        return wrench, patch_outputs(self.inputs.workspace.patches, self.wheel_layout[w])

    def _state_call(self, w: int, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``_call`` without OOR, once per input state (``x`` exactly)."""
        key = (w, x.tobytes())
        if key not in self._memo:
            self._memo[key] = self._call(w, x)
        return self._memo[key]

    def _wheel_column(self, w: int, direction: np.ndarray, step: float) -> tuple[np.ndarray, np.ndarray]:
        """``(∂acc, ∂y_w)`` along ``direction`` of wheel w's inputs."""
        x0 = self.x0[w]
        d_wrench, d_y = _central_difference(lambda h: self._state_call(w, x0 + h * direction), step)
        return self.outputs[w] @ d_wrench, d_y

    def state_jacobians(self, q_steps: np.ndarray | None = None, v_steps: np.ndarray | None = None,
                        v_columns=None) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """``(A_q, A_v, C_q, C_v)`` (class docstring) with the steps of each coordinate and
        velocity (default ``position_steps``, ``VELOCITY_STEP_MPS``); ``v_columns``: the
        velocities whose columns are wanted (default all; the others are left −AC's)."""
        st = self.inputs.structure
        q_steps = position_steps(self.inputs) if q_steps is None else q_steps
        v_steps = np.full(self.n, VELOCITY_STEP_MPS) if v_steps is None else v_steps
        v_wanted = np.zeros(self.n, dtype=bool)
        v_wanted[np.arange(self.n) if v_columns is None else v_columns] = True
        A_q, A_v = -np.array(st.AK, dtype=float), -np.array(st.AC, dtype=float)
        C_q, C_v = np.zeros((self.m, self.n)), np.zeros((self.m, self.n))
        for w in range(4):
            Mq, Mv = self.maps[w]
            for A, C, M, steps, wanted in ((A_q, C_q, Mq, q_steps, None), (A_v, C_v, Mv, v_steps, v_wanted)):
                for j in _moving_columns(M, wanted):
                    da, dy = self._wheel_column(w, M[:, j], steps[j])
                    A[:, j] += da
                    C[self.rows[w], j] = dy
        return A_q, A_v, C_q, C_v

    def oor_difference(self, w: int, order: float, beta: float) -> tuple[np.ndarray, np.ndarray]:
        """``(∂acc, ∂y)`` per unit amplitude of the OOR ``cos(order (beta + c))`` on wheel w:
        that wheel's contact alone changes."""
        def at(h):
            ex = excitation(self.inputs.model.n_dof, *_single_oor(w, h, order))
            return self._call(w, self.x0[w], beta, ex)

        d_wrench, d_y = _central_difference(at, RADIUS_STEP_M)
        dy = np.zeros(self.m)
        dy[self.rows[w]] = d_y
        return self.outputs[w] @ d_wrench, dy


def _moving_columns(M: np.ndarray, wanted: np.ndarray | None = None) -> np.ndarray:
    """Coordinates j whose column ``M[:, j]`` of a wheel's input map moves its contact: any
    input but the rim's turn about its axle (``WW.ROLLING_INPUT``), which enters only through
    the rolling angle that the linearisation holds fixed (``evaluate``'s ``beta``).
    ``wanted``: a mask of the coordinates asked for."""
    acting = np.ones(M.shape[0], dtype=bool)
    acting[WW.ROLLING_INPUT] = False
    moves = np.any(M[acting] != 0.0, axis=0)
    return np.flatnonzero(moves if wanted is None else moves & wanted)


def _central_difference(evaluate_at, step: float) -> tuple[np.ndarray, np.ndarray]:
    """``(f(+h) - f(-h)) / 2h`` of both parts of ``evaluate_at(h) = (accelerations, outputs)``
    at h = ``step``, halved up to ``STEP_HALVINGS`` times while a contact patch close to
    lift-off vanishes (or one appears) under it."""
    for halvings in range(STEP_HALVINGS + 1):
        h = step * 0.5 ** halvings
        try:
            (ap, yp), (am, ym) = evaluate_at(h), evaluate_at(-h)
        except PatchMismatch:
            if halvings == STEP_HALVINGS:
                raise
            continue
        return (ap - am) / (2 * h), (yp - ym) / (2 * h)


def _separating_samples(phases: np.ndarray) -> list[tuple[float, float]]:
    """(order, rolling angle) pairs at which the deviation cos(order (beta + c_k)) and its rate
    separate the patches' phases c_k: order 0 (the constant offset, no rate), order 1 in
    quadrature (the rate) and, with several patches, orders spreading the phase differences
    over half a turn, each at two rolling angles in quadrature."""
    samples = [(0.0, 0.0), (1.0, 0.0), (1.0, 0.5 * math.pi)]
    if len(phases) < 2:
        return samples
    spread = max(float(np.ptp(phases)), 1e-3)
    for j in range(1, 2 * len(phases)):
        order = j * math.pi / (2 * len(phases) * spread)
        samples += [(order, 0.0), (order, 0.5 * math.pi / order)]
    return samples
