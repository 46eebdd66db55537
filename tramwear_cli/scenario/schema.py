"""Typed schema of a scenario case, with every default in one place.

A case is the ``base`` section of a scenario with one value of each swept key filled in.
Every key is optional; the defaults are the generic tram of docs/tram_data.md §12 and
the baseline of docs/design.md §3. The solver defaults are provisional (to be tuned by the
simulation layer) and live only in ``SolverModel``.

Mm and km/h appear here because this is the file format (the edge); the resolved case
carries ``operation.speed_mps`` in SI.
"""

from __future__ import annotations

from typing import Annotated, Any, Literal, Mapping, Optional

from pydantic import AfterValidator, BaseModel, BeforeValidator, ConfigDict, Field, PlainValidator, model_validator

from tramwear_cli.choices import check_choice
from tramwear_cli.materials import STEEL_POISSON, STEEL_YOUNG_MODULUS_PA
from tramwear_cli.profiles.geometry import BACK_TO_BACK_M, GAUGE_MEASURING_DEPTH_M, TRACK_GAUGE_M
from tramwear_cli.profiles.placement import MAX_INCLINATION
from tramwear_cli.scenario.orders import parse_orders
from tramwear_cli.scenario.values import FLEXIBILITIES, FRICTION_ALIASES, FRICTION_VARIANTS, WHEELSETS
from tramwear_cli.wheels import WHEELS
from tramwear_cli.track.speed import DEFAULT_LATERAL_ACCELERATION_MPS2, curving_speed_mps, kmh_to_mps
from tramwear_cli.vehicle.parameters import DEFAULT_PARAMETERS as _TRAM
from tramwear_cli.track.support import (EMBEDDED_POINT_LOSS_FACTOR, EMBEDDED_TRACK, MAX_HYSTERETIC_LOSS_FACTOR,
                                        SUPPORT_DAMPING_MODELS, SUPPORTS)


def _one_of(allowed: tuple[str, ...], aliases=None):
    def check(value: str) -> str:
        return check_choice(value, allowed, aliases=aliases)  # the rule the commands follow too ("did you mean 'II'?")

    return check


def _no_bool(value: object) -> object:
    if isinstance(value, bool):  # YAML yes/no/true would otherwise pass as 1.0/0.0
        raise ValueError(f"{value!r} is not a number")
    return value


Number = Annotated[float, BeforeValidator(_no_bool)]
Integer = Annotated[int, BeforeValidator(_no_bool)]

MAX_TIME_STEP_S = 1.0e-3

AUTO_TIME_STEP_MAX_S = 1.2e-4
"""Default of ``solver.auto_time_step_max_s``, the longest automatic step (s); its evidence is
with the rule, ``linear.stability.AUTO_TIME_STEP_MAX_S``."""


def _auto_or_seconds(what: str, allowed, bounds: str):
    """A validator of ``auto`` or a number of seconds for which ``allowed(x)`` holds; its
    errors name ``what`` and the ``bounds``."""
    def check(value: object) -> float | str:
        if value == "auto":
            return "auto"
        try:
            x = float(_no_bool(value))
        except (TypeError, ValueError):
            raise ValueError(f"expected {what} in seconds or 'auto', got {value!r}") from None
        if not allowed(x):
            raise ValueError(f"{bounds} (or 'auto'), got {value!r}")
        return x
    return check


_time_step = _auto_or_seconds("a time step", lambda dt: 0.0 < dt <= MAX_TIME_STEP_S,
                              f"a time step must be above 0 and at most {MAX_TIME_STEP_S:g} s")
"""``auto`` or a step in (0, 1e-3] s."""


TimeStep = Annotated[float | Literal["auto"], PlainValidator(_time_step)]

MAX_TRANSIENT_S = 60.0

REST_START_TRANSIENT_S = 0.2
"""``solver.transient_s: auto`` of a unit that starts at rest (``solver.unit_start: rest``):
the OOR is ramped in over its first half (and a lightly damped mode near the excitation
lengthens it, ``linear.transient``). 0.2 → 0.4 s changed E by 0.2 %."""

LINEAR_START_TRANSIENT_S = 0.05
"""``solver.transient_s: auto`` of a unit that starts on the linear steady response
(``solver.unit_start: linear``): what is left to decay is only the difference between the
linear and the nonlinear response. At R = 60 m (configurations D and A, the solid axle,
friction IV, 40 km/h; orders 2–40, both front wheels) E after 0.05 s agrees with the rest
start at twice its transient within 0.034 % of max |E| (the rest start at its own transient:
within 0.23 %); without the wait, within 0.072 % (docs/simulation.md, "Start of a unit")."""


_transient = _auto_or_seconds("a time", lambda t: 0.0 <= t <= MAX_TRANSIENT_S,
                              f"a transient must be between 0 and {MAX_TRANSIENT_S:g} s")
"""``auto`` or a wait in [0, 60] s."""


Transient = Annotated[float | Literal["auto"], PlainValidator(_transient)]


def resolved_transient_s(transient_s: float | str, unit_start: str) -> float:
    """``solver.transient_s`` with ``auto`` resolved for ``solver.unit_start``."""
    if transient_s != "auto":
        return float(transient_s)
    return LINEAR_START_TRANSIENT_S if unit_start == "linear" else REST_START_TRANSIENT_S


def _orders(value: object) -> list[int]:
    return parse_orders(value)


def _wheels(value: object) -> list[str]:
    names = [part.strip() for part in value.split(",")] if isinstance(value, str) else value
    if not isinstance(names, (list, tuple)) or not names:
        raise ValueError(f"{value!r} is not a list of wheels; allowed: {', '.join(WHEELS)}")
    for name in names:
        check_choice(name, WHEELS, "wheel ")
    return [name for name in WHEELS if name in names]  # canonical order, no duplicates


def _oor_files(value: dict[str, str]) -> dict[str, str]:
    for name in value:
        if name not in WHEELS:
            raise ValueError(f"wheel {name!r} is not allowed; allowed: {', '.join(WHEELS)}")
    return {name: value[name] for name in WHEELS if name in value}


def _inclination(value: object) -> float:
    """Rail inclination as tan of its angle: a number (0.025) or a ratio ``"1:40"``."""
    if isinstance(value, str):
        head, sep, tail = value.partition(":")
        try:
            ratio = float(head) / float(tail) if sep else float(value)
        except (ValueError, ZeroDivisionError):
            raise ValueError(f"expected a ratio like '1:40' or a number (tan of the angle), got {value!r}") from None
    else:
        ratio = float(_no_bool(value))
    if not 0.0 <= ratio <= MAX_INCLINATION:
        hint = " (unquoted, YAML reads 1:40 as the sexagesimal number 100: write '1:40' in quotes)" \
            if ratio > 1.0 else ""
        raise ValueError(f"a rail inclination must be between 0 (upright) and {MAX_INCLINATION:g} (1:10), "
                         f"got {value!r}{hint}")
    return ratio


Inclination = Annotated[float, PlainValidator(_inclination)]

Choice = lambda allowed, aliases=None: Annotated[str, AfterValidator(_one_of(allowed, aliases))]  # noqa: E731


class _Section(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


def _two_digits(value: float) -> float:
    return float(f"{value:.2g}")


_EMB = EMBEDDED_TRACK


class TrackModel(_Section):
    """Ideal track: constant-radius curve bending left, or straight (docs/design.md §3); the
    rail rigid (default, as in the reference study) or on an elastic support."""

    curve_radius_m: Optional[Number] = Field(60.0, gt=0.0, le=1.0e5)
    """Curve radius (m); ``null`` = straight track."""
    cant_mm: Number = Field(0.0, ge=0.0, le=200.0)
    """Cant: height of the outer rail above the inner (mm)."""
    support: Choice(SUPPORTS) = "rigid"
    """``rigid``: ideal rigid rails; ``elastic``: under each wheel a rail mass on a damped
    support spring to ground, laterally and vertically (``track.elastic``; the values below,
    defaults: 60R2 in an embedded rail system, docs/tram_data.md §12.9)."""
    support_damping_model: Choice(SUPPORT_DAMPING_MODELS) = "hysteretic"
    """``hysteretic``: the support's loss factor ``support_loss_factor`` over the ETC band (Maxwell
    arms; the stiffnesses below are its storage stiffness at 5 Hz); ``viscous``: the dashpots
    ``support_damping_*`` (the model for ballasted track)."""
    rail_mass_vertical_kg: Number = Field(_two_digits(_EMB.vertical_mass), gt=0.0, le=1.0e4)
    """Effective rail mass per wheel moving vertically (kg; elastic support only)."""
    rail_mass_lateral_kg: Number = Field(_two_digits(_EMB.lateral_mass), gt=0.0, le=1.0e4)
    """Effective rail mass per wheel moving laterally (kg)."""
    support_stiffness_vertical_n_per_m: Number = Field(_two_digits(_EMB.vertical_stiffness), gt=0.0, le=1.0e10)
    """Vertical point stiffness of the rail support under a wheel (N/m)."""
    support_stiffness_lateral_n_per_m: Number = Field(_two_digits(_EMB.lateral_stiffness), gt=0.0, le=1.0e10)
    """Lateral point stiffness of the rail support under a wheel (N/m)."""
    support_loss_factor: Number = Field(EMBEDDED_POINT_LOSS_FACTOR, gt=0.0, le=MAX_HYSTERETIC_LOSS_FACTOR)
    """Loss factor of the point support (``hysteretic`` only): ¾ × the foundation's (embedding
    compound 0.25 → 0.1875)."""
    support_damping_vertical_n_s_per_m: Number = Field(_two_digits(_EMB.vertical_damping), ge=0.0, le=1.0e7)
    """Vertical damping of the rail support under a wheel (N·s/m; ``viscous`` only)."""
    support_damping_lateral_n_s_per_m: Number = Field(_two_digits(_EMB.lateral_damping), ge=0.0, le=1.0e7)
    """Lateral damping of the rail support under a wheel (N·s/m; ``viscous`` only)."""
    gauge_mm: Number = Field(TRACK_GAUGE_M * 1e3, ge=1300.0, le=1500.0)
    """Track gauge (mm) at ``gauge_measuring_depth_mm`` below the top of rail. The rail profiles
    are drawn for 1435 mm at 10 mm; another value moves the rails (``profiles.placement``)."""
    gauge_measuring_depth_mm: Number = Field(GAUGE_MEASURING_DEPTH_M * 1e3, gt=0.0, le=30.0)
    """Depth below the top of rail at which the gauge is measured (mm; 14 in EN 13848-1, 10 in tram practice)."""
    inclination: Inclination = 0.0
    """Rail inclination towards the track centre: tan of its angle or a quoted ratio ``'1:40'``;
    0 = upright (the tram's grooved rails, default)."""


class OperationModel(_Section):
    """Constant speed: from the lateral acceleration in the curve or given directly."""

    lateral_acceleration_mps2: Optional[Number] = Field(None, gt=0.0, le=3.0)
    """Uncompensated lateral acceleration (m/s²) setting v = sqrt(a R); default 0.65
    (``tramwear_cli.track.speed.DEFAULT_LATERAL_ACCELERATION_MPS2``) when no speed is given."""
    speed_kmh: Optional[Number] = Field(None, gt=0.0, le=120.0)
    """Speed (km/h); required on straight track; excludes ``lateral_acceleration_mps2``."""


class VehicleModel(_Section):
    flexibility: Choice(FLEXIBILITIES) = "D"
    """Configuration A–D (docs/design.md §3); D = flexible axle bridge + resilient wheels."""
    axle_stiffness_factor: Number = Field(1.0, gt=0.0, le=100.0)
    """c_eff: scales bending and lateral stiffness of the axle bridge (frequencies ∝ √c_eff)."""
    wheelset: Choice(WHEELSETS) = "irw"
    axle_yaw_misalignment_mrad: tuple[Annotated[Number, Field(ge=-5.0, le=5.0)],
                                      Annotated[Number, Field(ge=-5.0, le=5.0)]] = (0.0, 0.0)
    """[front, rear] yaw of each axle bridge in the bogie frame at which its primary springs
    are unloaded (mrad, > 0 nose to the left): an assembly misalignment of the axles. On straight
    track it sets the running state of independently rotating wheels, which have no
    centring of their own (docs/findings.md, "IRW on straight track"); 0 (default): none."""
    flange_back_mm: Number = Field(BACK_TO_BACK_M * 1e3, ge=1300.0, le=1450.0)
    """Flange-back distance (back-to-back of the wheels' inner faces, mm); the wheel profiles
    are drawn for 1380 mm. Another value moves the wheels on the track (``profiles.placement``)."""


class ParametersModel(_Section):
    """The physical parameter set of the tram module (``vehicle.parameters.TramParameters``),
    units in the names; every default is the generic tram's value with its source in
    docs/tram_data.md §12 and the reasons in docs/vehicle_model.md §3. A value changed here
    changes only that parameter: derived values follow (the rubber's and the primary
    bushings' damping from their loss factors, the wheel load from the masses), the
    inertias stay."""

    carbody_mass_kg: Number = Field(_TRAM.carbody_mass, gt=0.0, le=1.0e5)
    """Car-body share carried by this bogie (kg); sets the wheel load (9.4 t axle load by
    default). Estimate, docs/tram_data.md §12.3; its inertias are kept."""
    hub_mass_kg: Number = Field(_TRAM.hub_mass, gt=0.0, le=2.0e3)
    """Wheel hub, each (kg; unsprung against the rubber). Derived, docs/tram_data.md §12.3."""
    rim_mass_kg: Number = Field(_TRAM.rim_mass, gt=0.0, le=2.0e3)
    """Wheel rim (tyre), each (kg; on the rail side of the rubber). docs/tram_data.md §12.3 (RW12)."""
    primary_kx_n_per_m: Number = Field(_TRAM.primary_kx, gt=0.0, le=1.0e9)
    """Primary bushing, longitudinal stiffness, each (N/m). Derived, docs/tram_data.md §12.5."""
    primary_ky_n_per_m: Number = Field(_TRAM.primary_ky, gt=0.0, le=1.0e9)
    """Primary bushing, lateral stiffness, each (N/m). Derived, docs/tram_data.md §12.5."""
    primary_kz_n_per_m: Number = Field(_TRAM.primary_kz, gt=0.0, le=1.0e9)
    """Primary bushing, vertical stiffness, each (N/m; also sets its pitch stiffness
    k_z · 0.15²). Estimate (static deflection ≈ 17 mm), docs/tram_data.md §12.5."""
    primary_loss_factor: Number = Field(_TRAM.primary_loss_factor, gt=0.0, le=1.0)
    """Loss factor of the primary rubber (–). Estimate, docs/tram_data.md §12.5."""
    secondary_kz_n_per_m: Number = Field(_TRAM.secondary_kz, gt=0.0, le=1.0e9)
    """Secondary spring, vertical stiffness, each of 4 (N/m). Estimate, docs/tram_data.md §12.5."""
    rubber_radial_stiffness_n_per_m: Number = Field(_TRAM.rubber_radial_stiffness, gt=0.0, le=1.0e10)
    """Resilient wheel rubber, radial stiffness of the whole wheel in x and z (N/m;
    configurations B, D). Published range 50–200 kN/mm, docs/tram_data.md §12.6."""
    rubber_axial_stiffness_n_per_m: Number = Field(_TRAM.rubber_axial_stiffness, gt=0.0, le=1.0e10)
    """Resilient wheel rubber, axial stiffness (N/m). Estimate, docs/tram_data.md §12.6."""
    rubber_loss_factor: Number = Field(_TRAM.rubber_loss_factor, gt=0.0, le=1.0)
    """Loss factor of the wheel rubber (–). Estimate (not found published), docs/tram_data.md §12.6."""
    bridge_mode1_hz: Number = Field(_TRAM.bridge_mode1_hz, gt=0.0, le=1.0e3)
    """First free bending mode of the axle bridge (Hz; configurations C, D), the FE model's
    tuning target. Project input, docs/tram_data.md §12.7."""
    bridge_mode2_hz: Number = Field(_TRAM.bridge_mode2_hz, gt=0.0, le=1.0e3)
    """Second free bending mode of the axle bridge (Hz). Project input, docs/tram_data.md §12.7."""
    bridge_modal_damping: Number = Field(_TRAM.bridge_modal_damping, ge=0.0, le=0.5)
    """Modal damping ratio of the bridge's bending modes (–). Estimate, docs/tram_data.md §12.7."""

    @model_validator(mode="after")
    def _bridge_modes_in_order(self) -> "ParametersModel":
        if not self.bridge_mode2_hz > self.bridge_mode1_hz:
            raise ValueError(f"bridge_mode2_hz ({self.bridge_mode2_hz:g}) must be above bridge_mode1_hz "
                             f"({self.bridge_mode1_hz:g})")
        return self


PARAMETER_FIELDS: dict[str, str] = {
    "carbody_mass_kg": "carbody_mass", "hub_mass_kg": "hub_mass", "rim_mass_kg": "rim_mass",
    "primary_kx_n_per_m": "primary_kx", "primary_ky_n_per_m": "primary_ky", "primary_kz_n_per_m": "primary_kz",
    "primary_loss_factor": "primary_loss_factor", "secondary_kz_n_per_m": "secondary_kz",
    "rubber_radial_stiffness_n_per_m": "rubber_radial_stiffness",
    "rubber_axial_stiffness_n_per_m": "rubber_axial_stiffness", "rubber_loss_factor": "rubber_loss_factor",
    "bridge_mode1_hz": "bridge_mode1_hz", "bridge_mode2_hz": "bridge_mode2_hz",
    "bridge_modal_damping": "bridge_modal_damping",
}
"""Scenario key of ``parameters`` -> field of ``TramParameters`` (SI, the same value)."""


class ContactModel(_Section):
    friction: Choice(FRICTION_VARIANTS, FRICTION_ALIASES) = "I"
    """Friction variant I–IV (docs/design.md §4 table)."""
    wheel_profile: str = "baseline"
    """``baseline``, ``case_a`` or a profile file path (checked by the loader)."""
    rail_profile: str = "ri60n"
    """``ri60n`` or a profile file path (checked by the loader)."""
    wear_map: str = "jendel"
    """``jendel`` (the built-in map, ``wear.wear_map.WearMap``) or a wear-map file path
    (``wear.map_file``; checked by the loader)."""
    wear_map_velocity_ramp_mps: Number = Field(0.1, ge=0.0, le=10.0)
    """Full width (m/s) of the smooth ramps that replace the sliding-velocity steps of a
    stepped map (0 = the steps as cited; not used by a ``linear`` map file)."""
    wear_map_pressure_ramp: Number = Field(0.1, ge=0.0, le=2.0)
    """Full width of the ramps across the pressure steps, as a fraction of the hardness H."""
    young_modulus_gpa: Number = Field(STEEL_YOUNG_MODULUS_PA / 1e9, ge=50.0, le=400.0)
    """Young's modulus E of wheel and rail in the contact (GPa): Hertz, Kalker's coefficients,
    FASTSIM and Polach take E* = E/(2(1 − ν²)) and G = E/(2(1 + ν)) from it and ν."""
    poisson_ratio: Number = Field(STEEL_POISSON, ge=0.0, lt=0.5)
    """Poisson's ratio ν of wheel and rail in the contact."""


class ExcitationModel(_Section):
    orders: Annotated[list[int], BeforeValidator(_orders)] = Field(default_factory=lambda: list(range(1, 46)))
    """OOR orders θ: ranges ``1-45``, lists or both ``[1-10, 20, 30-45]`` (docs/design.md §2)."""
    amplitude_m: Number = Field(1.0e-6, gt=0.0, le=1.0e-3)
    """A0 of the initial radius deviation A0 cos(θβ) (m); small so that the response is linear."""
    wheels: Annotated[list[str], BeforeValidator(_wheels)] = Field(
        default_factory=lambda: ["front_outer", "front_inner"]
    )
    """Excited wheels; each gets its own OOR run per order."""
    oor_file: Annotated[dict[str, str], AfterValidator(_oor_files)] = Field(default_factory=dict)
    """Measured OOR per wheel: wheel name -> OOR file (``excitation.oor``; paths relative
    to the scenario file). The initial OOR of ``tramwear evolve``; the single-order ETC
    runs impose their own harmonic and do not use it."""


class SolverModel(_Section):
    """Numerical settings. Defaults chosen by the convergence study of the simulation layer
    (benchmarks/convergence.py, R = 60 m case D; figures in docs/simulation.md)."""

    time_step_s: TimeStep = "auto"
    """Integrator time step (s), or ``auto`` (default): per case, 0.8 of the scheme's stability
    limit at the settled state, at most ``auto_time_step_max_s`` and at most one wear sample of
    rolling (``linear.stability.auto_time_step``; the step taken is in every unit row,
    ``time_step_s``). With ``contact_damping: implicit`` (the default) the limit is the Hertz
    contact's (3.9e-4 s at R = 60 m), so the shipped cases take the cap, 1.2e-4 s, a step at
    which E at R = 60 m is within 0.46 / 0.94 % of max |E| (outer / inner) of dt = 2e-5 s;
    explicitly the creep damping sets it, and it falls with the speed (5.1e-5 s at R = 60 m,
    22.5 km/h, configuration D; 2.4e-5 s at 10 km/h). A number is taken as it is, and a case
    whose number is beyond its limit fails with the limit in its reason."""
    auto_time_step_max_s: Number = Field(AUTO_TIME_STEP_MAX_S, gt=0.0, le=MAX_TIME_STEP_S)
    """Longest step ``time_step_s: auto`` takes (s; default 1.2e-4), set by accuracy: the error
    grows as dt² (docs/simulation.md, "Integrator"). 8e-5 s, the cap before, gives the results
    of before (and their case ids)."""
    contact_damping: Choice(("implicit", "explicit")) = "implicit"
    """How the integrator takes the contact forces' dependence on the velocities (the creep
    forces and the normal damping act as stiff dampers on the light rims): ``implicit``
    (default), linearly implicit with their Jacobian at the settled state, which lifts the
    step's stability limit sixfold at R = 60 m (6.5e-5 → 3.9e-4 s); ``explicit``, at the
    predicted velocity only (the scheme before the key existed, bit for bit). The forces
    themselves are evaluated in full at every step either way (``kernel.implicit_contact_correction``,
    docs/simulation.md "Integrator")."""
    fastsim_grid: tuple[Annotated[Integer, Field(ge=2, le=100)], Annotated[Integer, Field(ge=2, le=100)]] = (24, 12)
    """FASTSIM elements [nx along the rolling direction, ny across]. The front outer wheel's
    flange-root patch (7 × 1.5 mm, Jendel's seizure zone in its centre) sets it: at R = 60 m
    E(42) is 0.0189 / 0.0223 / 0.0244 / 0.0242 at 12×6 / 16×8 / 24×12 / 48×24, so 24×12 is the
    coarsest grid within 1 % of max |E| of the finer ones (docs/simulation.md, "Numbers");
    tread patches converge at 12×6 already (front inner within 1.5 %), which is ≈ 2.2× faster."""
    force_grid: tuple[Annotated[Integer, Field(ge=2, le=100)], Annotated[Integer, Field(ge=2, le=100)]] | None = None
    """FASTSIM elements of the creep forces at every step [nx, ny], no finer than
    ``fastsim_grid`` (which stays the wear's grid); null (default): ``fastsim_grid`` for both.
    A coarser force grid is a draft setting: at R = 60 m, 12×6 makes FASTSIM's share of a
    step 4× cheaper but moves E by 6.7 % of max |E| on the front outer wheel (0.8 % on the
    inner): the dynamics depends on the creep forces' slopes, which coarse grids resolve
    worse than the forces (docs/simulation.md, "Discretisation and cost")."""
    wear_sample_mm: Number = Field(1.0, ge=0.0, le=10.0)
    """Rolling distance between evaluations of the wear while it is recorded (mm): the wear
    is evaluated every ``floor(wear_sample_mm / (V dt))`` steps (0: every step) and laid over
    the material swept in between, centred on the evaluation (``kernel.integrate_kernel``).
    It does not act on the dynamics. The hold attenuates order θ by sinc(θ s / 2r): 0.08 % at
    order 45 for 1 mm (r = 0.32 m). At R = 60 m a step of 1.2e-4 s rolls 0.75 mm, so the wear is
    evaluated every step (at the 4e-5 s step of before, every 4th: E moved by < 0.1 % of max |E|
    against every step).
    Keep it below the bin length (2.8 mm at 720 bins)."""
    wear_wheels: Choice(("excited", "all")) = "excited"
    """Wheels whose wear an ETC unit evaluates while it records: ``excited`` (default), the
    excited wheel, and on a solid axle (``vehicle.wheelset: solid``) also the other wheel of
    its wheelset, whose wear the coupled ETC takes; ``all``, every wheel (the scheme before the
    key existed: how one wheel's OOR wears the others). The wear does not act on the dynamics,
    so the evaluated wheels' rows are the same bit for bit; the other wheels' rows keep their
    contact statistics and carry NaN wear. At R = 60 m a recording step of a front outer unit
    costs 118 µs instead of 157 µs (docs/performance.md, "Fifth round")."""
    settle_s: Number = Field(0.3, ge=0.0, le=60.0)
    """True dynamics run from the Newton steady state before the OOR is applied (s): a check
    that the state is steady (the steady state itself does not depend on it)."""
    unit_start: Choice(("linear", "rest")) = "linear"
    """How an OOR run starts from the settled state: ``linear`` (default), on the steady
    harmonic response of the model linearised there (``linear.response.periodic_start``; the
    OOR on at full amplitude), so that only the nonlinear remainder has to decay; ``rest``, at
    the settled state with the OOR ramped in, waiting for the free vibration that switching
    it on excites (longer where a lightly damped mode is near, ``linear.transient``; the
    scheme before the key existed, bit for bit with ``revolutions: 2``). At R = 60 m the
    linear start agrees with the rest start at twice its transient within 0.034 % of max |E|
    and waits 0.05 s instead of 0.2–1.5 s (docs/simulation.md, "Start of a unit")."""
    transient_s: Transient = "auto"
    """Time after the start before wear is recorded (s), or ``auto`` (default): 0.05 s for
    ``unit_start: linear``, 0.2 s for ``rest`` (the OOR ramped in over its first half; the
    shortest wait of the mode rule there). A number is taken as it is."""
    revolutions: Integer = Field(1, ge=1, le=100)
    """Wheel revolutions over which the wear is accumulated and averaged (default 1). Started on
    the linear steady response (``unit_start: linear``) a unit's run is periodic in one
    revolution of its wheel from the start: against 4 revolutions, 1 changes E by at most
    0.052 % of max |E| and 2 by 0.017 % (r60 D, both front wheels; the solid axle, friction IV,
    40 km/h, B: ≤ 0.033 %; B's inner order 24 on its nearly undamped rim roll 0.27 %;
    docs/simulation.md "Start of a unit"). 2 was the default with the rest start (2 → 4: 0.2 %)."""
    circumferential_bins: Integer = Field(720, ge=8, le=100_000)
    """Bins of the circumferential wear grid; bin k covers [2πk/n, 2π(k+1)/n) of material angle."""
    method: Literal["time", "linear"] = "time"
    """``time``: one time-domain run per order; ``linear``: the steady harmonic response of the
    model linearised once at the settled state (docs/linear.md; same unit rows, milliseconds
    per order; E within 3.3 % of max |E| of the time domain at R = 60 m for tread and flank
    contact; not valid yet for a wheel in conformal flange-root contact, docs/linear.md)."""

    @model_validator(mode="after")
    def _force_grid_within_fastsim_grid(self) -> "SolverModel":
        if self.force_grid is not None and any(f > w for f, w in zip(self.force_grid, self.fastsim_grid)):
            raise ValueError(
                f"force_grid {list(self.force_grid)} is finer than fastsim_grid {list(self.fastsim_grid)}; "
                f"fastsim_grid is the finest grid a run uses (the wear's): refine it too, or set force_grid "
                f"to null for one grid")
        return self

    @property
    def transient_time_s(self) -> float:
        return resolved_transient_s(self.transient_s, self.unit_start)


class CaseModel(_Section):
    """One fully specified case (the ``base`` section of a scenario)."""

    track: TrackModel = TrackModel()
    operation: OperationModel = OperationModel()
    vehicle: VehicleModel = VehicleModel()
    contact: ContactModel = ContactModel()
    excitation: ExcitationModel = ExcitationModel()
    solver: SolverModel = SolverModel()
    parameters: ParametersModel = ParametersModel()

    @classmethod
    def from_resolved(cls, case: Mapping[str, Any]) -> "CaseModel":
        """The model of a resolved case dict (``Case.to_dict()``, as handed to the workers),
        without what the loader added to it (``case_id``, ``operation.speed_mps``)."""
        if isinstance(case, CaseModel):
            return case
        return cls.model_validate({name: {k: v for k, v in case[name].items() if k != "speed_mps"}
                                   for name in cls.model_fields if name in case})

    @property
    def speed_mps(self) -> float:
        return case_speed_mps(self.track, self.operation)


def case_speed_mps(track: TrackModel, operation: OperationModel) -> float:
    """The case's speed (m/s): ``speed_kmh`` if given, else the curving speed of the lateral
    acceleration (default 0.65 m/s²). The loader rejects the combinations that set no speed."""
    if operation.speed_kmh is not None:
        return kmh_to_mps(operation.speed_kmh)
    accel = operation.lateral_acceleration_mps2
    return curving_speed_mps(track.curve_radius_m,
                             DEFAULT_LATERAL_ACCELERATION_MPS2 if accel is None else accel)


SECTIONS: dict[str, type[_Section]] = {
    name: info.annotation for name, info in CaseModel.model_fields.items()  # type: ignore[misc]
}
"""Section name -> model; the leaf keys of a case are ``section.field``."""

LEAF_KEYS: tuple[str, ...] = tuple(f"{s}.{f}" for s, model in SECTIONS.items() for f in model.model_fields)
"""Every dotted key a sweep or an override may name."""

TOP_LEVEL_KEYS: tuple[str, ...] = ("name", "description", "base", "sweep")
