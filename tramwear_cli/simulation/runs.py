"""Python drivers around the integrator kernel: one run = one call, outputs as arrays."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from tramwear_cli.simulation import layout as L
from tramwear_cli.simulation.kernel import MAX_PATCHES, integrate_kernel
from tramwear_cli.simulation.setup import KernelInputs


@dataclass(frozen=True, eq=False)
class RunOutput:
    status: int
    steps: int
    q: np.ndarray
    v: np.ndarray
    wear: np.ndarray          # (4, n_bins) accumulated wear (m), not yet per revolution
    revolutions: np.ndarray   # (4,) revolutions actually recorded per wheel
    stats: np.ndarray         # (4, S_SIZE)
    patches: np.ndarray       # (4, MAX_PATCHES, K_SIZE) contact of the final state
    n_patches: np.ndarray     # (4,)

    @property
    def ok(self) -> bool:
        return self.status == L.STATUS_OK

    @property
    def reason(self) -> str:
        return L.STATUS_REASONS[self.status]

    def wear_per_revolution(self) -> np.ndarray:
        out = np.zeros_like(self.wear)
        for w in range(4):
            if self.revolutions[w] > 0:
                out[w] = self.wear[w] / self.revolutions[w]
        return out


def run(inputs: KernelInputs, q: np.ndarray, v: np.ndarray, n_steps: int, *,
        oor_amp: np.ndarray | None = None, oor_order: np.ndarray | None = None,
        ramp_s: float = 0.0, record_from_step: int = 0, revolutions: int = 0,
        extra_damping: np.ndarray | None = None, spin_row0: np.ndarray | None = None,
        t_start: float = 0.0) -> RunOutput:
    """Integrate ``n_steps`` from (q, v) (copied, not modified).

    ``spin_row0``: each rim's rotation about its axle at the reference instant of the
    rolling angle (default: at ``q``), so that beta = Omega_s t + ry - ry0.
    """
    n = inputs.model.n_dof
    q = np.array(q, dtype=np.float64)
    v = np.array(v, dtype=np.float64)
    if oor_amp is None:
        oor_amp = np.zeros(4)
    if oor_order is None:
        oor_order = np.zeros(4)
    if extra_damping is None:
        extra_damping = np.zeros(n)
    if spin_row0 is None:
        spin_row0 = inputs.spin_row @ q
    wear = np.zeros((4, inputs.n_bins))
    record_state = np.zeros((4, 3))
    stats = np.zeros((4, L.S_SIZE))
    stats[:, L.S_N_MIN] = np.inf
    climb_state = np.zeros(4)
    last_patches = np.zeros((4, MAX_PATCHES, L.K_SIZE))
    last_n = np.zeros(4, dtype=np.int64)
    w_arr = inputs.wheel_arrays
    r_arr = inputs.rail_arrays
    status, steps = integrate_kernel(
        q, v, float(t_start), int(n_steps), inputs.a0, inputs.AK, inputs.AC, inputs.Bw,
        inputs.rim_map, inputs.rim_centre, inputs.side, inputs.rail_dy, inputs.rail_dpsi,
        np.ascontiguousarray(extra_damping, dtype=np.float64), inputs.bounded,
        np.ascontiguousarray(spin_row0, dtype=np.float64),
        np.ascontiguousarray(oor_amp, dtype=np.float64),
        np.ascontiguousarray(oor_order, dtype=np.float64), float(ramp_s), inputs.par,
        inputs.wear_params, inputs.nx, inputs.ny, *w_arr, *r_arr,
        int(record_from_step), int(revolutions), wear, record_state, stats, climb_state,
        last_patches, last_n)
    recorded = np.where(record_state[:, 2] > 0, float(revolutions), 0.0)
    return RunOutput(status=int(status), steps=int(steps), q=q, v=v, wear=wear,
                     revolutions=recorded, stats=stats, patches=last_patches, n_patches=last_n)


def recording_steps(inputs: KernelInputs, revolutions: int, margin: float = 0.06) -> int:
    """Steps needed so that every wheel completes ``revolutions`` revolutions: the nominal
    revolution time 2π r0 / V plus a margin for wheels rolling on a larger radius (the
    slowest-turning wheel sets the length)."""
    par = inputs.par
    t_rev = 2.0 * math.pi / par[L.P_SPIN_RATE]
    return int(math.ceil(revolutions * t_rev * (1.0 + margin) / inputs.dt))
