"""Rubber with a constant loss factor: the Maxwell chain and its assembly into the vehicle.

References: the target is the hysteretic element k(1 + iη) over the band (Nashif, Jones &
Henderson 1985); a cycle of amplitude X dissipates π k'' X² = π η k' X² (energy of a linear
viscoelastic element per cycle, e.g. Nashif et al. §3.2); causality makes k' rise
as ω^α with tan(απ/2) = η for an exactly constant loss (Kjartansson 1979).
"""

from __future__ import annotations

import functools
import math

import numpy as np
import pytest
import scipy.integrate

from tramwear_cli.vehicle import TramParameters, build_vehicle_model
from tramwear_cli.vehicle.hysteretic import constant_loss_chain

BAND = np.geomspace(5.0, 150.0, 60)
ETA_TOL = 0.04
"""Relative tolerance on the loss factor over 5–150 Hz: the 3-arm fit's ripple is −2.3 %/+3.4 %."""


@functools.lru_cache(maxsize=4)
def build(config="D", damping="hysteretic"):
    return build_vehicle_model(TramParameters(rubber_damping_model=damping), flexibility=config, wheelset="irw",
                               axle_stiffness_factor=1.0, speed_mps=6.245, curve_radius_m=60.0)


def test_chain_loss_factor_constant_over_band():
    chain = constant_loss_chain(160e6, 0.15, 105.0, (5.0, 150.0), 3)
    np.testing.assert_allclose(chain.loss_factor(BAND), 0.15, rtol=ETA_TOL)
    assert chain.complex_stiffness(105.0).real == pytest.approx(160e6, rel=1e-12)


def test_chain_storage_follows_causal_dispersion():
    """k'(150 Hz)/k'(5 Hz) against the exactly constant-loss (constant-Q) element
    k* ∝ (iω)^α, tan(απ/2) = η, whose storage grows as ω^α (Kjartansson 1979, JGR 84:4737)."""
    chain = constant_loss_chain(1.0, 0.15, 27.4, (5.0, 150.0), 3)
    ratio = chain.complex_stiffness(150.0).real / chain.complex_stiffness(5.0).real
    alpha = 2.0 / math.pi * math.atan(0.15)
    assert ratio == pytest.approx(30.0**alpha, rel=0.01)


def _element(model, label):
    """Static stiffness k0 and the arms (M_ss, C_ss, coupling row) of the rubber component
    acting on the coordinate ``label`` (a rim coordinate relative to its hub)."""
    i = model.dof_index(label)
    wheel, _, comp = label.split(".")
    name = {"x": "x", "y": "y", "z": "z", "roll": "roll", "yaw": "yaw", "torsion": "torsion"}[comp]
    arms = [j for j in model.internal_dofs if model.dof_labels[j].startswith(f"{wheel}.rubber.{name}.arm")]
    assert len(arms) == 3
    k0 = model.stiffness_parts["rubber"][i, i]
    C = model.C
    return i, k0, arms, C


def _assembled_complex_stiffness(model, label, f):
    """Condense the element's arms out of the assembled M, C: k*(ω) = k0 + Σ C_qs (−iω C_sq)/(iω M_ss + C_ss)."""
    i, k0, arms, C = _element(model, label)
    w = 2 * math.pi * np.asarray(f)
    out = np.full(w.shape, k0, dtype=complex)
    for s in arms:
        out += C[i, s] * (-1j * w * C[s, i]) / (1j * w * model.M[s, s] + C[s, s])
    return out


@pytest.mark.parametrize("label, k_ref, f_ref", [("front_outer.rim.z", 160e6, 105.0),
                                                 ("rear_inner.rim.torsion", 2.0e6, 81.0)])
def test_assembled_rubber_has_constant_loss_factor(label, k_ref, f_ref):
    model = build()
    ks = _assembled_complex_stiffness(model, label, BAND)
    np.testing.assert_allclose(ks.imag / ks.real, 0.15, rtol=ETA_TOL)
    assert _assembled_complex_stiffness(model, label, f_ref).real == pytest.approx(k_ref, rel=1e-9)


@pytest.mark.parametrize("f_hz", [5.0, 28.0, 100.0, 150.0])
def test_energy_dissipated_per_cycle(f_hz):
    """Time integration of the assembled arm equations under u = X sin ωt: ∮F du = π η k' X²."""
    model = build()
    i, k0, arms, C = _element(model, "front_outer.rim.z")
    X, w = 1e-4, 2 * math.pi * f_hz
    m = np.array([model.M[s, s] for s in arms])
    c_ss = np.array([C[s, s] for s in arms])
    c_sq = np.array([C[s, i] for s in arms])
    c_qs = np.array([C[i, s] for s in arms])

    def rhs(t, y):  # y = [arm elongations w_s, dissipated work]
        u, du = X * math.sin(w * t), X * w * math.cos(w * t)
        dw = (-c_ss * y[:3] - c_sq * du) / m
        force = k0 * u + c_qs @ y[:3]
        return np.concatenate([dw, [force * du]])

    period = 2 * math.pi / w
    settle = 2 * period + 4.0 / min(c_ss / m)  # slowest arm relaxed to e^-4
    n_settle = math.ceil(settle / period)
    t0, t1 = n_settle * period, (n_settle + 1) * period
    sol = scipy.integrate.solve_ivp(rhs, (0.0, t1), np.zeros(4), rtol=1e-9, atol=1e-13, dense_output=True)
    work = sol.sol(t1)[3] - sol.sol(t0)[3]
    storage = _assembled_complex_stiffness(model, "front_outer.rim.z", f_hz).real
    assert work == pytest.approx(math.pi * 0.15 * storage * X**2, rel=ETA_TOL)


def test_arms_keep_the_equations_dissipative_and_mass_definite():
    model = build()
    assert np.linalg.eigvalsh(model.M).min() > 0.0
    gyro = model.damping_parts["gyroscopic"]
    sym = 0.5 * ((model.C - gyro) + (model.C - gyro).T)
    assert np.linalg.eigvalsh(sym).min() > -1e-9 * np.abs(model.C).max()
    arms = model.internal_dofs
    assert np.all(model.K[arms] == 0.0) and np.all(model.f_const[arms] == 0.0)
    assert np.all(model.rim_map[:, :, arms] == 0.0)


def test_viscous_option_is_the_former_model():
    """``rubber_damping_model='viscous'``: c = η k/ω at each reference frequency, no arms."""
    p = TramParameters(rubber_damping_model="viscous")
    model = build(damping="viscous")
    assert len(model.internal_dofs) == 0
    i = model.dof_index("front_outer.rim.z")
    c = model.damping_parts["rubber"][i, i]
    assert c == pytest.approx(0.15 * p.rubber_radial_stiffness / (2 * math.pi * 105.0), rel=1e-12)
    assert model.K[i, i] == pytest.approx(p.rubber_radial_stiffness, rel=1e-12)


def test_unknown_damping_model_is_refused():
    with pytest.raises(ValueError, match="rubber_damping_model"):
        TramParameters(rubber_damping_model="fractional")
