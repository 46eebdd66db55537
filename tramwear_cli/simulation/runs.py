"""Python drivers around the integrator kernel: one run = one call, outputs as arrays."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from tramwear_cli.simulation import layout as L
from tramwear_cli.simulation.bundles import excitation, new_recorder
from tramwear_cli.simulation.kernel import integrate_kernel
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
    wear_wheels: np.ndarray   # (4,) bool: the wheels whose wear the run evaluated

    @property
    def ok(self) -> bool:
        return self.status == L.STATUS_OK

    @property
    def reason(self) -> str:
        return L.STATUS_REASONS[self.status]

    def wear_per_revolution(self) -> np.ndarray:
        """(4, n_bins) wear per recorded revolution (m); NaN on a wheel whose wear the run
        did not evaluate (``run(..., wear_wheels=...)``), 0 on one that recorded nothing."""
        out = np.zeros_like(self.wear)
        for w in range(4):
            if not self.wear_wheels[w]:
                out[w] = np.nan
            elif self.revolutions[w] > 0:
                out[w] = self.wear[w] / self.revolutions[w]
        return out


def run(inputs: KernelInputs, q: np.ndarray, v: np.ndarray, n_steps: int, *,
        oor_amp: np.ndarray | None = None, oor_order: np.ndarray | None = None,
        ramp_s: float = 0.0, record_from_step: int = 0, revolutions: int = 0,
        extra_damping: np.ndarray | None = None, spin_row0: np.ndarray | None = None,
        t_start: float = 0.0, harmonics: tuple | None = None, wear_wheels=None) -> RunOutput:
    """Integrate ``n_steps`` from (q, v) (copied, not modified).

    ``spin_row0``: each rim's rotation about its axle at the reference instant of the
    rolling angle (default: at ``q``), so that beta = Omega_s t + ry - ry0. ``harmonics``:
    (amplitudes, orders, phases), each (4, m), of a measured OOR per wheel (``bundles.excitation``).
    ``wear_wheels``: (4,) booleans, the wheels whose wear is evaluated while recording
    (default all); the wear does not act on the dynamics, so the others' results are the same.
    """
    q = np.array(q, dtype=np.float64)
    v = np.array(v, dtype=np.float64)
    ex = excitation(inputs.model.n_dof, oor_amp, oor_order, ramp_s,
                    inputs.spin_row @ q if spin_row0 is None else spin_row0, extra_damping, harmonics,
                    wear_wheels)
    rec = new_recorder(inputs.n_bins)
    status, steps = integrate_kernel(q, v, float(t_start), int(n_steps), int(record_from_step),
                                     int(revolutions), inputs.structure, ex, inputs.params,
                                     inputs.tables, inputs.workspace, rec)
    recorded = np.where(rec.record_state[:, 2] > 0, float(revolutions), 0.0)
    return RunOutput(status=int(status), steps=int(steps), q=q, v=v, wear=rec.wear_bins,
                     revolutions=recorded, stats=rec.stats, patches=rec.last_patches,
                     n_patches=rec.last_n_patches, wear_wheels=ex.wear_wheels != 0.0)


def recording_steps(inputs: KernelInputs, revolutions: int, margin: float = 0.06) -> int:
    """Steps needed so that every wheel completes ``revolutions`` revolutions: the nominal
    revolution time 2π r0 / V plus a margin for wheels rolling on a larger radius (the
    slowest-turning wheel sets the length)."""
    t_rev = 2.0 * math.pi / inputs.params.spin_rate
    return int(math.ceil(revolutions * t_rev * (1.0 + margin) / inputs.dt))
