"""What the wheel sees below the contact: the support of the rail.

The baseline track is rigid and ideal, as in the reference study (docs/design.md §3). Its only
dissipation at the wheel–rail interface is the normal contact damping (``contact.damping``).
The optional elastic track (``track.support: elastic``) gives each wheel's rail contact point a rail mass
on a support spring to ground, laterally and vertically (``track.elastic``); its default
values are those of a continuously supported embedded grooved rail, derived below. The
support dissipates either with a constant loss factor over the ETC band (``hysteretic``, the
default: the embedding compound is an elastomer, modelled like the vehicle's rubber) or
through one dashpot per direction (``viscous``: the right loss at one frequency only; the
model for the ballasted values, whose loss factor 1 is far outside a constant-loss chain).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from tramwear_cli.materials import STEEL_YOUNG_MODULUS_PA

SUPPORTS = ("rigid", "elastic")
"""Values of ``track.support``."""
SUPPORT_DAMPING_MODELS = ("hysteretic", "viscous")
"""Values of ``track.support_damping_model``: a constant loss factor over the band (Maxwell
arms, ``track.elastic``) or one dashpot per direction."""


def damping_ratio(damping: float, stiffness: float, mass: float) -> float:
    """ζ = c / (2 √(k m)) of a mass on a spring–damper."""
    return damping / (2.0 * math.sqrt(stiffness * mass))


@dataclass(frozen=True)
class RailSupport:
    """The rail under one wheel as a point mass on a spring–damper to ground, in each of the
    lateral and vertical directions (SI: kg, N/m, N·s/m). ``damping_model`` 'viscous': the
    dashpots ``*_damping``; 'hysteretic': the springs have the loss factor ``loss_factor`` over
    the band and the stiffnesses are their storage stiffness at its low end (``track.elastic``),
    the dashpots are not used."""

    vertical_mass: float
    vertical_stiffness: float
    vertical_damping: float
    lateral_mass: float
    lateral_stiffness: float
    lateral_damping: float
    damping_model: str = "viscous"
    loss_factor: float = 0.0

    def __post_init__(self) -> None:
        if self.damping_model not in SUPPORT_DAMPING_MODELS:
            raise ValueError(f"damping_model must be one of {SUPPORT_DAMPING_MODELS}, got {self.damping_model!r}")

    @property
    def vertical_frequency_hz(self) -> float:
        return math.sqrt(self.vertical_stiffness / self.vertical_mass) / (2.0 * math.pi)

    @property
    def lateral_frequency_hz(self) -> float:
        return math.sqrt(self.lateral_stiffness / self.lateral_mass) / (2.0 * math.pi)


@dataclass(frozen=True)
class BeamOnFoundation:
    """A rail as an infinite Euler–Bernoulli beam on a continuous (Winkler) viscoelastic
    foundation, in one bending plane: bending stiffness EI (N·m²), mass per length m' (kg/m,
    with whatever moves with the rail: the sleepers of ballasted track), foundation modulus
    k_f (N/m²) and its loss factor η."""

    bending_stiffness: float
    mass_per_length: float
    foundation_modulus: float
    loss_factor: float

    @property
    def beta(self) -> float:
        """Wavenumber β = (k_f / 4EI)^¼ (1/m) of the static deflection line."""
        return (self.foundation_modulus / (4.0 * self.bending_stiffness)) ** 0.25

    def point_support(self) -> tuple[float, float, float]:
        """(m, k, c): the single mass–spring–damper whose point receptance matches the beam's
        below its cut-on frequency ω₀ = √(k_f/m').

        The beam's static point stiffness is k = 8 EI β³ = 2 k_f/β (Hetényi 1946, *Beams on
        Elastic Foundation*, §2). Below ω₀ its point receptance is (1/k)(1 − ω²/ω₀²)^(−¾)
        (the foundation stiffness k_f − m'ω² enters as k_f^¾), ≈ (1/k)(1 + ¾ ω² m'/k_f), which a
        point mass m on k reproduces to first order in ω² with m = ¾ k m'/k_f = 1.5 m'/β. A
        foundation loss factor η enters the same way: k_f(1 + iη) gives k(1 + i¾η), i.e. a
        dashpot c = ¾ η k/ω. Evaluated at the mass's own frequency ω_r = √(k/m) (= √(4/3) ω₀,
        independent of EI), c = 1.5 η k_f/(β ω_r): the right loss at the rail resonance, the
        frequency at which the rail moves most. (The ``hysteretic`` support uses the loss
        factor ¾ η itself at every frequency of the band instead of c.)"""
        beta = self.beta
        k = 2.0 * self.foundation_modulus / beta
        m = 1.5 * self.mass_per_length / beta
        omega_r = math.sqrt(k / m)
        c = 0.75 * self.loss_factor * k / omega_r
        return m, k, c


def rail_support(vertical: BeamOnFoundation, lateral: BeamOnFoundation) -> RailSupport:
    """The ``RailSupport`` of a rail with the given vertical and lateral beam data."""
    mv, kv, cv = vertical.point_support()
    ml, kl, cl = lateral.point_support()
    return RailSupport(vertical_mass=mv, vertical_stiffness=kv, vertical_damping=cv,
                       lateral_mass=ml, lateral_stiffness=kl, lateral_damping=cl)


RAIL_MASS_PER_M = 59.75
"""60R2 (Ri60N) grooved rail, kg/m (EN 14811; docs/tram_data.md T9)."""
RAIL_I_VERTICAL_M4 = 3.2e-5
"""Second moment of area for vertical bending (m⁴). Estimate: the 60R2 sheet's value was not
found; a 60 kg/m flat-bottom rail of similar height has 3.217·10⁻⁵ m⁴ (60E1, e.g. the track
model of Mathematical Problems in Engineering 2017, 5872419, Table 1) and 2.93·10⁻⁵ m⁴ (AS 60 kg)."""
RAIL_I_LATERAL_M4 = 5.0e-6
"""Second moment of area for lateral bending (m⁴). Estimate: 60E1 5.1·10⁻⁶, AS 60 kg 4.90·10⁻⁶ m⁴;
the grooved rail's wider head and foot make the true value larger (a stiffer, lighter
effective rail laterally: m ∝ β⁻¹ ∝ I^¼)."""

EMBEDDED_FOUNDATION_MODULUS_PA = 30.0e6
"""Foundation modulus of an embedded rail (N/m² = N/m per m of rail), vertical and lateral.
Estimate: embedded rail systems (e.g. EDILON Corkelast ERS, whose brochure states continuous
vertical and lateral support with tuneable stiffness but gives no figure) are designed for a
rail deflection of the order of a millimetre under a tram wheel load; 30 MN/m² gives
0.8 mm under the 46 kN static wheel load with the 60R2 section (k = 2 k_f/β = 58 MN/m; 1.0 mm
with the hysteretic support's static stiffness k₀ = 0.79 k, ``track.elastic``). The lateral modulus
is taken equal (the compound encloses the rail on both sides; no measured value found)."""
EMBEDDED_LOSS_FACTOR = 0.25
"""Loss factor of the embedding compound (polyurethane/cork elastomer). Estimate: of the order
of a resilient rail pad's, 0.25 (Mathematical Problems in Engineering 2017, 5872419, Table 1)."""
EMBEDDED_POINT_LOSS_FACTOR = 0.75 * EMBEDDED_LOSS_FACTOR
"""Loss factor of the point support, ¾ η = 0.1875 (``BeamOnFoundation.point_support``: the
foundation's k_f(1 + iη) gives the point stiffness k(1 + i¾η)); default of
``track.support_loss_factor``."""

EMBEDDED_TRACK = rail_support(
    BeamOnFoundation(STEEL_YOUNG_MODULUS_PA * RAIL_I_VERTICAL_M4, RAIL_MASS_PER_M,
                     EMBEDDED_FOUNDATION_MODULUS_PA, EMBEDDED_LOSS_FACTOR),
    BeamOnFoundation(STEEL_YOUNG_MODULUS_PA * RAIL_I_LATERAL_M4, RAIL_MASS_PER_M,
                     EMBEDDED_FOUNDATION_MODULUS_PA, EMBEDDED_LOSS_FACTOR))
"""The default elastic track: 60R2 in an embedded rail system (values in docs/tram_data.md)."""

BALLAST_SLEEPER_SPACING_M = 0.6
BALLAST_HALF_SLEEPER_KG = 150.0
BALLAST_PAD_STIFFNESS_NPM = 200.0e6
BALLAST_BALLAST_STIFFNESS_NPM = 25.0e6
BALLAST_LOSS_FACTOR = 1.0
"""Ballasted track per rail and sleeper (documented alternative values): rail pad 200 MN/m,
ballast/subgrade 25 MN/m per half sleeper, half sleeper 150 kg, spacing 0.6 m, ballast loss
factor 1. Ranges of these magnitudes are tabulated by Knothe & Grassie 1993 (*Veh. Syst.
Dyn.* 22:209–262) after Grassie, Gregory, Harrison & Johnson 1982 (*J. Mech. Eng. Sci.*
24:77–90); the figures here follow the track model of Mathematical Problems in Engineering
2017, 5872419, Table 1 (pad 225 kN/mm, half sleeper 170 kg, ballast 20 kN/mm, spacing 0.55 m,
ballast loss factor 1), rounded. Below the rail-on-pad resonance (several hundred Hz) the pad
is stiff against the ballast: rail and sleepers move together on the ballast, so the foundation
is the series stiffness of pad and ballast per sleeper spacing and the moving mass includes the
sleepers."""


def _ballasted_vertical() -> BeamOnFoundation:
    k_series = 1.0 / (1.0 / BALLAST_PAD_STIFFNESS_NPM + 1.0 / BALLAST_BALLAST_STIFFNESS_NPM)
    return BeamOnFoundation(STEEL_YOUNG_MODULUS_PA * RAIL_I_VERTICAL_M4,
                            RAIL_MASS_PER_M + BALLAST_HALF_SLEEPER_KG / BALLAST_SLEEPER_SPACING_M,
                            k_series / BALLAST_SLEEPER_SPACING_M, BALLAST_LOSS_FACTOR)


BALLASTED_TRACK = rail_support(
    _ballasted_vertical(),
    # Laterally the rail bends on its pads and fastenings (the sleepers are held by the
    # ballast shoulders): estimate, the vertical pad stiffness per sleeper halved, rail only.
    BeamOnFoundation(STEEL_YOUNG_MODULUS_PA * RAIL_I_LATERAL_M4, RAIL_MASS_PER_M,
                     0.5 * BALLAST_PAD_STIFFNESS_NPM / BALLAST_SLEEPER_SPACING_M, EMBEDDED_LOSS_FACTOR))
"""Alternative values for a ballasted tram track (docs/tram_data.md); set them with the
``track.rail_*`` and ``track.support_*`` keys and ``track.support_damping_model: viscous``:
the ballast's loss (η = 1, friction between the grains and radiation into the ground rather
than a material's constant loss) is beyond what a constant-loss chain represents
(``MAX_HYSTERETIC_LOSS_FACTOR``)."""

MAX_HYSTERETIC_LOSS_FACTOR = 0.5
"""Largest ``track.support_loss_factor``. Causality makes a constant loss η stiffen the support
by (f₂/f₁)^α, tan(απ/2) = η, across the band: up to η = 0.5 the 3-arm chain holds η within
−2.1/+4.2 % over 5–150 Hz with a static stiffness k₀ ≥ 0.5 × the stated one; for the ballast's
point loss ¾ · 1 = 0.75 it would keep only 0.29 × the stated stiffness under a static load
and 4 × it at 130 Hz (the ripple −6.3/+6.7 %): no longer the track described by the stated
stiffness, so such a support is modelled with dashpots (``viscous``)."""


def support_of(track) -> RailSupport:
    """The ``RailSupport`` of a validated track section (``scenario.schema.TrackModel``)."""
    return RailSupport(
        vertical_mass=float(track.rail_mass_vertical_kg), vertical_stiffness=float(track.support_stiffness_vertical_n_per_m),
        vertical_damping=float(track.support_damping_vertical_n_s_per_m),
        lateral_mass=float(track.rail_mass_lateral_kg), lateral_stiffness=float(track.support_stiffness_lateral_n_per_m),
        lateral_damping=float(track.support_damping_lateral_n_s_per_m),
        damping_model=str(track.support_damping_model), loss_factor=float(track.support_loss_factor))
