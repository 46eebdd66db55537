"""Elastic track: a rail mass under each wheel, appended to the vehicle model's coordinates.

Each wheel's rail contact point gets two coordinates, the lateral (track y) and vertical
(track z) displacement of a rail mass that travels with the wheel (the co-moving lumped
track of multibody codes; its values: ``track.support``). Each sits on a support spring to
ground and carries no static load of its own (its weight is in the reference state, as the
rail's weight rests on its support before the tram arrives). The contact kernel takes the
rail's displacement and velocity into the contact search and the creepages, and applies the
contact force equal and opposite to the rail mass (``simulation.kernel.wheel_contact_kernel``).
Being coordinates of q, the rail masses enter the linearisation, the in-curve modes and the
integrator's stability check like any other.

The support dissipates in one of two ways (``RailSupport.damping_model``):

- ``hysteretic`` (default): a constant loss factor η_p over the ETC band, built like the
  vehicle's rubber (docs/vehicle_model.md §2.1): the spring k₀ of a generalised Maxwell chain
  (``vehicle.hysteretic.constant_loss_chain``, the vehicle's band and number of arms) plus
  one internal coordinate per arm (``vehicle.model.append_maxwell_arms``), listed in the
  model's ``internal_dofs`` with the element group ``track_support``. The stated support
  stiffness is the chain's storage stiffness at the band's low end (5 Hz, ``support_chain``):
  it comes from the foundation modulus of a rail designed for its deflection under a passing
  tram, a quasi-static figure. Causality then stiffens the support at higher frequencies
  (≈ (f/5 Hz)^α, tan(απ/2) = η_p: 1.47 k at 130 Hz) and softens it under a static load
  (k₀ = 0.79 k for η_p = 0.1875; docs/simulation.md "Elastic track").
- ``viscous``: one dashpot per direction, c = ¾ η k/ω_r (the loss at the rail resonance only).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from tramwear_cli.track.support import RailSupport
from tramwear_cli.vehicle.hysteretic import MaxwellChain, constant_loss_chain
from tramwear_cli.vehicle.model import append_maxwell_arms
from tramwear_cli.vehicle.parameters import DEFAULT_PARAMETERS
from tramwear_cli.wheels import WHEELS

RAIL_COORDINATES = ("y", "z")
"""Per wheel: the rail mass's lateral and vertical displacement (track frame)."""


def support_chain(stiffness: float, loss_factor: float, band_hz: tuple[float, float], n_arms: int) -> MaxwellChain:
    """The constant-loss chain of one support spring: loss factor ``loss_factor`` over
    ``band_hz`` and storage stiffness ``stiffness`` at ``band_hz[0]``."""
    return constant_loss_chain(stiffness, loss_factor, band_hz[0], band_hz, n_arms)


def rail_labels(wheel: str) -> tuple[str, str]:
    """Coordinate labels of the rail under ``wheel`` ('front_outer.rail.y', ...)."""
    return tuple(f"{wheel}.rail.{c}" for c in RAIL_COORDINATES)


def with_rail_masses(model, support: RailSupport, *,
                     band_hz: tuple[float, float] = DEFAULT_PARAMETERS.hysteretic_band_hz,
                     n_arms: int = DEFAULT_PARAMETERS.hysteretic_arms):
    """The vehicle model (``vehicle.VehicleModel``) with the four wheels' rail masses appended
    as coordinates n..n+7 (wheel by wheel, lateral then vertical), their support springs in
    the element group ``track_support`` and each rail mass as a body ``<wheel>.rail``. A
    ``hysteretic`` support adds its Maxwell arms after them (``band_hz``, ``n_arms``: the
    chain's band and size, those of the vehicle's rubber), labelled
    ``<wheel>.track_support.<y|z>.arm<i>``."""
    n = model.n_dof
    n_new = n + 2 * len(WHEELS)
    pad = lambda a: np.pad(a, ((0, n_new - n), (0, n_new - n)))  # noqa: E731
    M, K, C = pad(model.M), pad(model.K), pad(model.C)
    K_support = np.zeros((n_new, n_new))
    C_support = np.zeros((n_new, n_new))
    bodies = {name: (np.pad(T, ((0, 0), (0, n_new - n))), Mb) for name, (T, Mb) in model.body_maps.items()}
    labels = list(model.dof_labels)
    masses = (support.lateral_mass, support.vertical_mass)
    springs = (support.lateral_stiffness, support.vertical_stiffness)
    dampers = (support.lateral_damping, support.vertical_damping)
    hysteretic = support.damping_model == "hysteretic"
    arms: list[tuple[str, str, np.ndarray, float, float]] = []  # (group, label, row d, k_i, τ_i)
    for w, wheel in enumerate(WHEELS):
        T = np.zeros((6, n_new))
        for c in range(2):
            j = n + 2 * w + c
            M[j, j] = masses[c]
            if hysteretic:
                chain = support_chain(springs[c], support.loss_factor, band_hz, n_arms)
                K_support[j, j] = chain.k0
                d = np.zeros(n_new)
                d[j] = 1.0
                arms.extend(("track_support", f"{wheel}.track_support.{RAIL_COORDINATES[c]}.arm{i + 1}", d, k_i, tau_i)
                            for i, (k_i, tau_i) in enumerate(zip(chain.k, chain.tau)) if k_i > 0.0)
            else:
                K_support[j, j] = springs[c]
                C_support[j, j] = dampers[c]
            T[1 + c, j] = 1.0
        bodies[f"{wheel}.rail"] = (T, np.diag([0.0, masses[0], masses[1], 0.0, 0.0, 0.0]))
        labels.extend(rail_labels(wheel))
    K += K_support
    C += C_support
    f = np.pad(model.f_const, (0, n_new - n))
    rim_map = np.pad(model.rim_map, ((0, 0), (0, 0), (0, n_new - n)))
    stiffness_parts = {g: pad(a) for g, a in model.stiffness_parts.items()}
    stiffness_parts["track_support"] = K_support
    damping_parts = {g: pad(a) for g, a in model.damping_parts.items()}
    damping_parts["track_support"] = C_support
    reference = {g: pad(a) for g, a in model.reference_stiffness_parts.items()}
    if reference:   # the undamped mode problem sees each support at its stated stiffness
        reference["track_support"] = np.diag(np.concatenate([np.zeros(n), np.tile(springs, len(WHEELS))])) \
            if hysteretic else K_support
    internal = np.asarray(model.internal_dofs, dtype=np.int64)
    if arms:
        n_rail = n_new
        n_new, M, f, rim_map, stiffness_parts, damping_parts, bodies = append_maxwell_arms(
            arms, n_rail, M, f, rim_map, stiffness_parts, damping_parts, bodies)
        grow = lambda a: np.pad(a, ((0, n_new - n_rail), (0, n_new - n_rail)))  # noqa: E731
        K = grow(K)
        C = grow(C) + damping_parts["track_support"]   # the arms' terms (C_support is zero here)
        reference = {g: grow(a) for g, a in reference.items()}
        internal = np.concatenate([internal, np.arange(n_rail, n_new, dtype=np.int64)])
        labels.extend(label for _, label, _, _, _ in arms)
    return dataclasses.replace(
        model, dof_labels=tuple(labels), n_dof=n_new, M=M, C=C, K=K, f_const=f, rim_map=rim_map,
        stiffness_parts=stiffness_parts, damping_parts=damping_parts, body_maps=bodies,
        reference_stiffness_parts=reference, internal_dofs=internal,
        arm_groups=tuple(model.arm_groups) + tuple(g for g, _, _, _, _ in arms))


def rail_dofs(model) -> np.ndarray:
    """(4, 2) int64: the coordinate indices of each wheel's rail mass (lateral, vertical), −1
    for a rigid track (no such coordinates)."""
    out = np.full((len(WHEELS), 2), -1, dtype=np.int64)
    for w, wheel in enumerate(WHEELS):
        for c, label in enumerate(rail_labels(wheel)):
            if label in model.dof_labels:
                out[w, c] = model.dof_labels.index(label)
    return out
