"""From a resolved case to the kernel's arrays: done once per case.

The object layer (validated case, vehicle model, profiles, friction preset) is turned into
the kernel bundles of ``simulation.bundles`` here; the kernels never see other objects.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from functools import lru_cache
from typing import Mapping

import numpy as np
from threadpoolctl import threadpool_limits

from tramwear_cli.contact.friction import FRICTION_VARIANTS
from tramwear_cli.contact.tables import ContactTables, contact_tables
from tramwear_cli.profiles import load_rail_profile, load_wheel_profile
from tramwear_cli.profiles.placement import TrackPlacement, placed_rail
from tramwear_cli.scenario.schema import AUTO_TIME_STEP_MAX_S, CaseModel
from tramwear_cli.profiles.regions import flank_angle_rad, running_surface_max_angle_rad
from tramwear_cli.simulation import layout as L
from tramwear_cli.simulation.bundles import Params, Structure, Workspace, new_workspace, sparse_patterns
from tramwear_cli.curve import rail_offsets
from tramwear_cli.track.elastic import rail_dofs, with_rail_masses
from tramwear_cli.contact.damping import NORMAL_CONTACT_DAMPING_NSPM
from tramwear_cli.track.support import support_of
from tramwear_cli.simulation.vehicle_case import case_parameters, model_from_case
from tramwear_cli.vehicle import WHEELS, TramParameters, VehicleModel
from tramwear_cli.materials import (STEEL_CONTACT_MODULUS_PA, STEEL_POISSON, STEEL_SHEAR_MODULUS_PA,
                                    STEEL_YOUNG_MODULUS_PA, contact_modulus)
from tramwear_cli.wear import DEFAULT_HARDNESS_PA
from tramwear_cli.wear.wear_map import DEFAULT_WEAR_MAP, TableWearMap, WearMap
from tramwear_cli.wear.map_file import read_wear_map_file

CLIMB_DISTANCE_M = 2.0
"""Running distance over which Y/Q is averaged for the wheel-climb check (the 2 m window of
EN 14363's flange-climbing assessment)."""

WHEEL_SEARCH_STEP_M = 0.25e-3
"""Lateral step of the wheel-profile samples that the contact search scans (m). The search
cost is proportional to the samples over the rail head; the deepest point of each patch is
refined between samples, so 0.25 mm resolves even the ≈1 mm wide flange patch."""

LOSS_OF_CONTACT_S = 0.02
"""A wheel without any contact for longer than this ends the run (loss of contact)."""

SETTLING_TIME_STEP_S = 4.0e-5
"""The step with which a case of ``solver.time_step_s: auto`` is settled, before its own step
is known (``units.settle``). The steady state itself does not depend on it (Newton's method
solves the steady-state equations); settling then continues at the case's own step."""


EXPLICIT_CONTACT = dict(imp_rows=np.zeros(0, dtype=np.int64), imp_cols=np.zeros(0, dtype=np.int64),
                        imp_gain=np.zeros((0, 0)))
"""The ``Structure`` fields of the explicit scheme: no implicit contact correction."""


def implicit_contact_gain(rows: np.ndarray, cols: np.ndarray, block: np.ndarray, h: float) -> np.ndarray:
    """G = h B (I - h S B)^-1 of ``kernel.implicit_contact_correction``: with A_c nonzero only
    on ``rows`` × ``cols`` (B = A_c there) and S selecting, of the rows, those that are also
    columns, ``(I - h A_c) δ = r`` gives ``δ_cols = (I - h S B)^-1 r_cols`` and
    ``δ_rows = r_rows + G r_cols``: a small dense solve once per run instead of one per step."""
    select = (cols[:, None] == rows[None, :]).astype(float)
    inner = np.eye(len(cols)) - h * (select @ block)
    return np.ascontiguousarray(h * np.linalg.solve(inner.T, block.T).T)


def wear_every_steps(wear_sample_mm: float, speed_mps: float, time_step_s: float) -> int:
    """Steps per wear evaluation: as many as roll at most ``wear_sample_mm`` (at least one)."""
    per_step_mm = 1.0e3 * speed_mps * time_step_s
    return max(1, int(math.floor(wear_sample_mm / per_step_mm + 1.0e-9)))


def nadal_limit(flange_angle_rad: float, mu: float) -> float:
    """Nadal's flange-climb limit Y/Q = (tan γ − μ)/(1 + μ tan γ) (Nadal 1896)."""
    t = math.tan(flange_angle_rad)
    return (t - mu) / (1.0 + mu * t)


@dataclass(frozen=True, eq=False)
class KernelInputs:
    """Everything the integrator kernel needs for one case: the vehicle model it came from,
    the kernel bundles (``simulation.bundles``) and the run lengths of the solver section."""

    model: VehicleModel
    structure: Structure
    tables: ContactTables
    params: Params
    workspace: Workspace
    n_bins: int
    revolutions: int
    settle_s: float
    transient_s: float           # solver.transient_s, ``auto`` resolved
    auto_time_step: bool = False
    auto_time_step_max_s: float = AUTO_TIME_STEP_MAX_S   # solver.auto_time_step_max_s (used with auto_time_step)
    wear_sample_mm: float = 0.0
    implicit_contact: bool = False        # solver.contact_damping: implicit
    linear_start: bool = False            # solver.unit_start: linear
    contact_velocity_block: tuple | None = None   # (rows, cols, block) of the implicit part, once attached

    @property
    def dt(self) -> float:
        return float(self.params.dt)

    def at_time_step(self, dt: float) -> "KernelInputs":
        """These inputs with the integrator step ``dt`` (s) (and the wear's sampling in steps
        that goes with it); the same object if the step is already ``dt``."""
        if dt == self.dt:
            return self
        every = wear_every_steps(self.wear_sample_mm, float(self.params.speed), dt)
        moved = dataclasses.replace(self, params=self.params._replace(dt=float(dt), wear_every=every))
        if self.contact_velocity_block is None:
            return moved
        return moved.with_contact_velocity_block(*self.contact_velocity_block)

    def with_contact_velocity_block(self, rows: np.ndarray, cols: np.ndarray, block: np.ndarray) -> "KernelInputs":
        """These inputs with the contact's velocity dependence integrated implicitly
        (``kernel.implicit_contact_correction``): ``block`` = ∂a/∂v of the contact alone at
        the settled state on ``rows`` × ``cols`` (``linear.stability.contact_velocity_block``),
        the correction's gain computed for this step. Only for ``solver.contact_damping:
        implicit``; otherwise the inputs themselves."""
        if not self.implicit_contact:
            return self
        rows = np.ascontiguousarray(rows, dtype=np.int64)
        cols = np.ascontiguousarray(cols, dtype=np.int64)
        gain = implicit_contact_gain(rows, cols, np.asarray(block, dtype=float), 0.5 * self.dt)
        structure = self.structure._replace(imp_rows=rows, imp_cols=cols, imp_gain=gain)
        return dataclasses.replace(self, structure=structure, contact_velocity_block=(rows, cols, block))

    @property
    def spin_row(self) -> np.ndarray:
        """(4, n) rows of ``rim_map`` giving each rim's rotation about its axle."""
        return np.ascontiguousarray(self.structure.rim_map[:, 4, :])


WEAR_MAP_SMOOTHING_MPS = 0.1
WEAR_MAP_SMOOTHING_PRESSURE_RATIO = 0.1
"""Widths of the smooth ramps that replace the steps of Jendel's map in the simulation
(sliding velocity, m/s; pressure, fraction of H). The ETC linearises the wear response to
a 1 µm OOR; with the discontinuous map an element near a region boundary jumps by a factor
of 10–100 under that perturbation, and E stops being linear in the amplitude (measured:
E at order 17 changed sign between A0 = 1 µm and 2 µm). With these ramps E at 1 and 2 µm
agrees to < 0.1 % (benchmarks/convergence.py --amplitude-ratio 2). The ramps keep the map's
mean across each boundary (``wear.wear_map.WearMap``)."""


def simulation_wear_map(contact=None) -> WearMap | TableWearMap:
    """The KTH wear map of the simulation: the case's ``contact.wear_map`` (Jendel's map or
    the user's file, ``wear.map_file``), its steps smoothed by ramps of the case's widths
    (defaults: the values above). ``contact``: the case's contact section (``ContactModel``);
    None gives Jendel's map with the default ramps."""
    name = getattr(contact, "wear_map", "jendel")
    ramp_v = float(getattr(contact, "wear_map_velocity_ramp_mps", WEAR_MAP_SMOOTHING_MPS))
    ramp_p = float(getattr(contact, "wear_map_pressure_ramp", WEAR_MAP_SMOOTHING_PRESSURE_RATIO))
    if name == "jendel":
        return dataclasses.replace(DEFAULT_WEAR_MAP, velocity_smoothing_mps=ramp_v, pressure_smoothing_ratio=ramp_p)
    return read_wear_map_file(name, velocity_smoothing_mps=ramp_v, pressure_smoothing_ratio=ramp_p)


def track_placement(track, vehicle) -> TrackPlacement:
    """The rails' and wheels' placement of a case's track and vehicle sections (SI)."""
    return TrackPlacement(gauge=float(track.gauge_mm) / 1e3, gauge_depth=float(track.gauge_measuring_depth_mm) / 1e3,
                          inclination=float(track.inclination), flange_back=float(vehicle.flange_back_mm) / 1e3)


def elastic_constants(contact) -> tuple[float, float, float]:
    """(G Pa, ν, E* Pa) of a case's contact section; at the defaults the steel constants of
    ``materials`` themselves (the same bits)."""
    young = float(contact.young_modulus_gpa) * 1e9
    poisson = float(contact.poisson_ratio)
    if young == STEEL_YOUNG_MODULUS_PA and poisson == STEEL_POISSON:
        return STEEL_SHEAR_MODULUS_PA, STEEL_POISSON, STEEL_CONTACT_MODULUS_PA
    return young / (2.0 * (1.0 + poisson)), poisson, contact_modulus(young, poisson)


def kernel_inputs(case: CaseModel | Mapping, params: TramParameters | None = None) -> KernelInputs:
    """The one door from a case to the simulation: the vehicle model and the kernel inputs of
    a validated case (a resolved case dict, ``Case.to_dict()``, is validated first). Built once
    per process and case (the excitation section does not enter). ``params`` None: the
    case's own parameter set (``parameters`` section, ``vehicle_case.case_parameters``)."""
    case = CaseModel.from_resolved(case)
    return _kernel_inputs(case.track, case.operation, case.vehicle, case.contact, case.solver,
                          case_parameters(case) if params is None else params)


@lru_cache(maxsize=8)
@threadpool_limits.wrap(limits=1)   # one BLAS thread: M^-1 K etc. have the same bits in every process
def _kernel_inputs(track, operation, vehicle, contact, solver, params: TramParameters) -> KernelInputs:
    model = model_from_case(CaseModel(track=track, operation=operation, vehicle=vehicle), params)
    if track.support == "elastic":   # the rail masses become coordinates of q (track.elastic)
        model = with_rail_masses(model, support_of(track), band_hz=params.hysteretic_band_hz,
                                 n_arms=params.hysteretic_arms)
    speed = model.speed_mps
    friction = FRICTION_VARIANTS[contact.friction]
    wheel_profile = load_wheel_profile(contact.wheel_profile, ds=WHEEL_SEARCH_STEP_M)
    rail_profile = placed_rail(load_rail_profile(contact.rail_profile), track_placement(track, vehicle))
    tables = contact_tables(wheel_profile, rail_profile, r0=model.r0)
    shear_modulus, poisson, e_star = elastic_constants(contact)
    nx, ny = (int(v) for v in solver.fastsim_grid)
    force_nx, force_ny = (nx, ny) if solver.force_grid is None else (int(v) for v in solver.force_grid)
    auto_step = solver.time_step_s == "auto"
    dt = SETTLING_TIME_STEP_S if auto_step else float(solver.time_step_s)

    polach = friction.method == "polach"
    flank = flank_angle_rad(wheel_profile)   # of the case's wheel (70° on the parametric ones)
    scalars = Params(
        speed=float(speed), yaw_rate=float(model.yaw_rate), spin_rate=float(model.spin_rate), r0=float(model.r0),
        shear_modulus=shear_modulus, poisson=poisson, e_star=e_star,
        mu0=float(friction.mu0), fric_A=float(friction.A), fric_B=float(friction.B),
        polach_kA=float(friction.kA) if polach else 0.0, polach_kS=float(friction.kS) if polach else 0.0,
        friction_method=L.POLACH_FORCES if polach else L.FASTSIM_FORCES,
        hardness=float(DEFAULT_HARDNESS_PA), dt=dt,
        nadal_limit=nadal_limit(flank, friction.mu0), climb_distance=CLIMB_DISTANCE_M,
        loss_time=LOSS_OF_CONTACT_S,
        # Nadal's limit at the flank angle; the running surface (tread and flange root) up to 5°
        # below it: flank wear is not laid on the circumference (profiles.regions, docs/contact.md §1.4).
        running_max_angle=float(running_surface_max_angle_rad(flank)),
        wear=simulation_wear_map(contact).as_array(), nx=nx, ny=ny, force_nx=force_nx, force_ny=force_ny,
        wear_every=wear_every_steps(solver.wear_sample_mm, speed, dt))

    return KernelInputs(
        model=model,
        structure=structure_of(model, track.curve_radius_m),
        tables=tables,
        params=scalars,
        workspace=new_workspace(model.n_dof, tables.w_dr.size, nx, ny),
        n_bins=int(solver.circumferential_bins),
        revolutions=int(solver.revolutions),
        settle_s=float(solver.settle_s),
        transient_s=solver.transient_time_s,
        linear_start=solver.unit_start == "linear",
        auto_time_step=auto_step,
        auto_time_step_max_s=float(solver.auto_time_step_max_s),
        wear_sample_mm=float(solver.wear_sample_mm),
        implicit_contact=solver.contact_damping == "implicit",
    )


def structure_of(model: VehicleModel, curve_radius_m: float | None) -> Structure:
    """The kernel's ``Structure`` of a vehicle model on a curve of radius ``curve_radius_m``
    (m, None = straight): M^-1-scaled matrices, rim maps, rail offsets at the wheels and the
    bounded mask; the rail masses of an elastic track (``track.elastic``), if the model has them."""
    Minv = np.linalg.inv(model.M)
    rim_map = np.ascontiguousarray(model.rim_map, dtype=np.float64)
    rail_dy = np.zeros(4)
    rail_dpsi = np.zeros(4)
    for w in range(4):
        rail_dy[w], rail_dpsi[w] = rail_offsets(float(model.rim_centre[w, 0]), curve_radius_m)
    bounded = np.ones(model.n_dof)
    bounded[np.asarray(model.spin_dofs, dtype=int)] = 0.0  # free spin angles grow with time
    # The rubber's Maxwell-arm coordinates carry no static load: left free like the spins.
    bounded[model.internal_dofs] = 0.0
    rail_dof = rail_dofs(model)
    rail_inv_mass = np.zeros(rail_dof.shape)
    has_rail = rail_dof >= 0
    rail_inv_mass[has_rail] = 1.0 / np.diag(model.M)[rail_dof[has_rail]]
    AK = np.ascontiguousarray(Minv @ model.K)
    AC = np.ascontiguousarray(Minv @ model.C)
    Bw = np.ascontiguousarray(np.stack([Minv @ rim_map[w].T for w in range(4)]))
    return Structure(
        a0=np.ascontiguousarray(Minv @ model.f_const),
        AK=AK,
        AC=AC,
        Bw=Bw,
        rim_map=rim_map,
        rim_centre=np.ascontiguousarray(model.rim_centre, dtype=np.float64),
        side=np.ascontiguousarray(model.side, dtype=np.float64),
        rail_dy=rail_dy,
        rail_dpsi=rail_dpsi,
        bounded=bounded,
        contact_damping=np.full(4, NORMAL_CONTACT_DAMPING_NSPM),  # track.support
        rail_dof=rail_dof,
        rail_inv_mass=rail_inv_mass,
        **sparse_patterns(AK, AC, rim_map, Bw),
        **EXPLICIT_CONTACT,
    )
