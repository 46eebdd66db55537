"""Contact-library studies the inspection commands show: creep force–creepage curves of the
friction variants on a typical tread patch, and the profile pair's contact geometry against
the lateral shift (kinematic touch points, rolling-radius difference, loaded patches)."""

from __future__ import annotations

import math

import numpy as np

from tramwear_cli.contact.fastsim import fastsim
from tramwear_cli.contact.friction import FRICTION_VARIANTS
from tramwear_cli.contact.hertz import hertz
from tramwear_cli.contact.kinematic import touch_point, wheelset_geometry
from tramwear_cli.contact.polach import fastsim_flex_factor, polach
from tramwear_cli.contact.search import search_contact
from tramwear_cli.contact.tables import contact_tables
from tramwear_cli.materials import STEEL_POISSON, STEEL_SHEAR_MODULUS_PA
from tramwear_cli.profiles import load_rail_profile, load_wheel_profile

TYPICAL_WHEEL_LOAD_N = 46.1e3
"""Static wheel load of the generic tram module (9.42 t axle load, docs/vehicle_model.md)."""
TYPICAL_SPEED_MPS = math.sqrt(0.65 * 60.0)
"""Curving speed at R = 60 m and 0.65 m/s² lateral acceleration (22.5 km/h)."""


def typical_tread_patch(normal_force=TYPICAL_WHEEL_LOAD_N, wheel="baseline", rail="ri60n"):
    """Hertz patch of the centred wheel on its rail at ``normal_force`` (N): (A, B, HertzResult)."""
    tables = contact_tables(load_wheel_profile(wheel), load_rail_profile(rail))
    (p,) = search_contact(tables, 0.0, -50e-6)
    return p.A, p.B, hertz(p.A, p.B, normal_force)


def creep_curves(variants=("I", "II", "III", "IV"), creepages=None, normal_force=TYPICAL_WHEEL_LOAD_N,
                 speed=TYPICAL_SPEED_MPS, grid=20):
    """Lateral creep force coefficient -Fy/N against lateral creepage for each variant:
    FASTSIM with Polach's velocity-dependent law (I, II) or Polach's method (III, IV), and
    for III/IV also FASTSIM with the matched reduced slope (the wear evaluation)."""
    if creepages is None:
        creepages = np.concatenate([np.linspace(0.0, 0.01, 41), np.linspace(0.01, 0.3, 59)[1:]])
    A, B, h = typical_tread_patch(normal_force)
    G, nu = STEEL_SHEAR_MODULUS_PA, STEEL_POISSON
    out = {"creepage": np.asarray(creepages), "a": h.a, "b": h.b, "normal_force": normal_force,
           "speed": speed, "p0": h.max_pressure, "curves": {}}
    for name in variants:
        v = FRICTION_VARIANTS[name]
        fr = (v.A, v.B)
        if v.method == "fastsim":
            f = [-fastsim(h.a, h.b, normal_force, G, nu, v.mu0, 0.0, x, 0.0, grid, grid, speed=speed,
                          friction=fr).fy / normal_force for x in creepages]
            out["curves"][name] = {"main": np.array(f)}
        else:
            f = [-polach(h.a, h.b, normal_force, G, nu, v.mu0, 0.0, x, 0.0, kA=v.kA, kS=v.kS, friction=fr,
                         speed=speed).fy / normal_force for x in creepages]
            fw = []
            for x in creepages:
                mu = v.mu0 * ((1 - v.A) * math.exp(-v.B * speed * x) + v.A)  # Polach's global-slip mu
                k = fastsim_flex_factor(h.a, h.b, normal_force, G, nu, mu, v.kA, v.kS, 0.0, x)
                fw.append(-fastsim(h.a, h.b, normal_force, G, nu, mu, 0.0, x, 0.0, grid, grid,
                                   flex_factor=k).fy / normal_force)
            out["curves"][name] = {"main": np.array(f), "fastsim_matched": np.array(fw)}
    return out


def loaded_contacts(tables, u, tread_overlap=60e-6, flange_start=-0.02):
    """Patches of one wheel at shift u (m), pressed ``tread_overlap`` (m) below the position
    where its tread alone (wheel points s > flange_start) would touch: shows the two-point
    contact that a flange force produces, unlike the kinematic (rigid) touch."""
    w_dr = tables.w_dr.copy()
    s = tables.w_s0 + tables.w_ds * np.arange(len(w_dr))
    w_dr[s < flange_start] = -1.0  # remove the flange: the tread-only wheel
    tread_only = tables._replace(w_dr=w_dr)
    dz = touch_point(tread_only, u).dz - tread_overlap
    return search_contact(tables, u, dz)


def profile_geometry(wheels=("baseline", "case_a"), rail="ri60n", y_max=0.006, n=121):
    """Profiles, the kinematic wheelset geometry (touch points, Delta r) and the loaded
    contact patches of one wheel against the lateral shift, per wheel profile."""
    r = load_rail_profile(rail)
    y = np.linspace(-y_max, y_max, n)
    out = {"rail": r, "y": y, "wheels": {}}
    for name in wheels:
        w = load_wheel_profile(name)
        tables = contact_tables(w, r)
        loaded = [(u, p) for u in y for p in loaded_contacts(tables, u)]
        out["wheels"][name] = {"table": w, "geometry": wheelset_geometry(tables, y), "loaded": loaded}
    return out
