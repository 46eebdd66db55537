"""The settled curving state of a case and its file.

``SettledState`` is what settling a case gives (``units.settle``): the steady curving state,
its contact patches, the in-curve modes, for ``solver.method: linear`` the linearisation
(``units.linear``), for ``solver.unit_start: linear`` the linear model an OOR run starts from
(``response``) and, once ``run_baseline`` has run, the no-OOR baseline over the recording
window. ``save`` and ``load`` are its file in the result store
(``settled/<case id>.npz``; ``DIR/settled.npz`` of ``tramwear evolve``).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from tramwear_cli.linear.jacobian import Linearisation
from tramwear_cli.scenario.schema import CaseModel
from tramwear_cli.simulation.setup import KernelInputs, kernel_inputs

_CONTACT_VELOCITY_KEYS = ("contact_velocity.rows", "contact_velocity.cols", "contact_velocity.block")
"""The file's keys of ``SettledState.contact_velocity``."""

RESPONSE_ARRAYS = ("A_q", "A_v", "J", "J_rate", "patch_wheel", "patch_phase", "rolling_rate")
"""What the harmonic response needs of a linearisation (``linear.response.periodic_start``):
``SettledState.response``, for ``solver.unit_start: linear`` (``response.<name>`` in the file)."""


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
    linear: dict = field(default_factory=dict)   # solver.method linear: ``units.linear.case_arrays``
    info: dict = field(default_factory=dict)
    time_step_s: float = 0.0   # the step settling ended with (``solver.time_step_s: auto``); 0: unknown
    contact_velocity: tuple | None = None   # (rows, cols, block) the integrator takes implicitly (``units.settle``)
    response: dict = field(default_factory=dict)   # solver.unit_start linear: ``RESPONSE_ARRAYS`` of the state

    def response_model(self) -> Linearisation:
        """The linear model of ``response`` (without the patch outputs), for the harmonic
        response an OOR run starts from."""
        if not self.response:
            raise ValueError(f"settled state of case {self.case_id} has no linear response model "
                             f"(solver.unit_start: linear needs one): settle the case again")
        empty = np.zeros((0, len(self.q)))
        kw = {name: np.asarray(self.response[name]) for name in RESPONSE_ARRAYS}
        kw["patch_wheel"] = kw["patch_wheel"].astype(int)
        return Linearisation(q0=self.q, v0=self.v, C_q=empty, C_v=empty, G=np.zeros((0, len(kw["patch_wheel"]))),
                             G_rate=np.zeros((0, len(kw["patch_wheel"]))), y0=np.zeros(0), dof_labels=(), **kw)

    def inputs(self, case: CaseModel | dict) -> KernelInputs:
        """The kernel inputs of ``case`` (the case this state was settled from) at the step
        it was settled with: what every run from this state integrates with."""
        inputs = kernel_inputs(case)
        inputs = inputs.at_time_step(self.time_step_s) if self.time_step_s > 0.0 else inputs
        return inputs if self.contact_velocity is None else inputs.with_contact_velocity_block(*self.contact_velocity)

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
                 time_step_s=np.array(self.time_step_s),
                 **({} if self.contact_velocity is None else dict(zip(_CONTACT_VELOCITY_KEYS, self.contact_velocity))),
                 **{f"linear.{k}": a for k, a in self.linear.items()},
                 **{f"response.{k}": a for k, a in self.response.items()})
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
                       linear={k[7:]: d[k] for k in d.files if k.startswith("linear.")},
                       time_step_s=float(d["time_step_s"]) if "time_step_s" in d else 0.0,
                       contact_velocity=(tuple(d[k] for k in _CONTACT_VELOCITY_KEYS)
                                         if _CONTACT_VELOCITY_KEYS[0] in d else None),
                       response={k[9:]: d[k] for k in d.files if k.startswith("response.")})
