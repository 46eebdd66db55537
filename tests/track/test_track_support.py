"""The rail support: the normal contact damping's documented damping ratios, and the elastic
track's constant-loss (hysteretic) support assembled from Maxwell arms.

References: the hysteretic element k(1 + iη) over the band (Nashif, Jones & Henderson 1985,
*Vibration Damping*); the exactly constant-Q element k*(s) ∝ s^α, tan(απ/2) = η, whose storage
grows as ω^α (Kjartansson 1979, *J. Geophys. Res.* 84:4737) and whose mass–spring oscillator
has a closed-form eigenvalue; static equilibrium of a mass on the support under a constant
load, reached by integrating the assembled equations in time.
"""

import functools
import math

import numpy as np
import pytest
import scipy.integrate

from tramwear_cli.contact.damping import NORMAL_CONTACT_DAMPING_NSPM
from tramwear_cli.linear.modes import in_curve_modes
from tramwear_cli.scenario import ScenarioError, load_scenario
from tramwear_cli.scenario.schema import CaseModel
from tramwear_cli.simulation.setup import kernel_inputs
from tramwear_cli.simulation.vehicle_case import model_from_case
from tramwear_cli.track.elastic import rail_dofs, support_chain, with_rail_masses
from tramwear_cli.track.support import damping_ratio, support_of
from tramwear_cli.vehicle import DEFAULT_PARAMETERS as P
from tramwear_cli.vehicle import build_vehicle_model, default_contact_stiffness
from tramwear_cli.wheels import WHEELS

BAND = np.geomspace(5.0, 150.0, 60)
ETA_TOL = 0.04
"""Relative tolerance on the loss factor over 5–150 Hz: the 3-arm chain's ripple is −2.3/+3.5 %."""
ETA = 0.1875
"""The default point loss factor: ¾ × the embedding compound's 0.25."""


def test_documented_damping_ratios_of_the_unsprung_masses_on_hertz():
    model = build_vehicle_model(P, flexibility="C", wheelset="irw", axle_stiffness_factor=1.0,
                                speed_mps=6.245, curve_radius_m=60.0)
    k_n = default_contact_stiffness(model).vertical  # 1.05 GN/m at the static wheel load
    rigid_wheel = P.hub_mass + P.rim_mass + 0.5 * 450.6  # wheel + half the axle bridge (vehicle_model.md §3.1)
    assert damping_ratio(NORMAL_CONTACT_DAMPING_NSPM, k_n, rigid_wheel) == pytest.approx(0.07, abs=0.005)
    assert damping_ratio(NORMAL_CONTACT_DAMPING_NSPM, k_n, P.rim_mass) == pytest.approx(0.16, abs=0.005)


@functools.lru_cache(maxsize=2)
def _elastic(damping_model="hysteretic"):
    """(support, vehicle model with the rail masses) of the default elastic track."""
    track = CaseModel(track={"support": "elastic", "support_damping_model": damping_model}).track
    support = support_of(track)
    return support, with_rail_masses(model_from_case(CaseModel()), support)


def _rail_and_arms(model, w, c):
    """Index of wheel w's rail coordinate c (0 lateral, 1 vertical) and of its support's arms."""
    j = int(rail_dofs(model)[w, c])
    prefix = f"{WHEELS[w]}.track_support.{'yz'[c]}.arm"
    return j, [int(s) for s in model.internal_dofs if model.dof_labels[s].startswith(prefix)]


def _support_stiffness(model, j, arms, f_hz):
    """The support's complex stiffness at the rail coordinate j from the assembled matrices:
    the dynamic stiffness K − ω²M + iωC over j and its arms, the arms condensed out (they are
    loaded by nothing else), the rail mass's own inertia −ω²M_jj taken off."""
    idx = [j] + arms
    out = []
    for f in np.atleast_1d(f_hz):
        w = 2 * math.pi * f
        D = (model.K - w**2 * model.M + 1j * w * model.C)[np.ix_(idx, idx)]
        k = D[0, 0] - D[0, 1:] @ np.linalg.solve(D[1:, 1:], D[1:, 0])
        out.append(k + w**2 * model.M[j, j])
    return np.array(out)


@pytest.mark.parametrize("w, c", [(0, 0), (0, 1), (3, 1)])
def test_assembled_support_has_the_stated_loss_and_stiffness(w, c):
    """Loss factor k''/k' = η_p over 5–150 Hz; storage = the stated stiffness at 5 Hz (the
    quasi-static reference); storage at the rail resonance (130 Hz) stiffened by the constant-Q
    dispersion (130/5)^α."""
    support, model = _elastic()
    j, arms = _rail_and_arms(model, w, c)
    assert len(arms) == P.hysteretic_arms
    stated = (support.lateral_stiffness, support.vertical_stiffness)[c]
    ks = _support_stiffness(model, j, arms, BAND)
    np.testing.assert_allclose(ks.imag / ks.real, ETA, rtol=ETA_TOL)
    assert _support_stiffness(model, j, arms, 5.0)[0].real == pytest.approx(stated, rel=1e-9)
    alpha = 2.0 / math.pi * math.atan(ETA)
    assert _support_stiffness(model, j, arms, 130.0)[0].real == pytest.approx(stated * 26.0**alpha, rel=0.01)


def test_isolated_rail_mass_is_the_constant_q_oscillator():
    """Without the contact each rail mass sits on its support alone. On the constant-Q element
    k*(s) = k_ref (s/ω_ref)^α / cos(απ/2) (storage k_ref at ω_ref = 2π·5 Hz, loss η) the
    oscillator m s² + k*(s) = 0 has s = r e^{iπ/(2−α)}, r = (k_ref ω_ref^−α /(m cos(απ/2)))^{1/(2−α)}:
    frequency r/2π (161 Hz for the default rail instead of √(k/m)/2π = 130 Hz) and
    ζ = −cos(π/(2−α)) = 0.098."""
    support, model = _elastic()
    Minv = np.linalg.inv(model.M)
    modes = in_curve_modes(model, -Minv @ model.K, -Minv @ model.C)
    alpha = 2.0 / math.pi * math.atan(ETA)
    w_ref = 2 * math.pi * 5.0
    zeta = -math.cos(math.pi / (2 - alpha))
    for direction, m, k in (("vertical", support.vertical_mass, support.vertical_stiffness),
                            ("lateral", support.lateral_mass, support.lateral_stiffness)):
        r = (k * w_ref**-alpha / (m * math.cos(math.pi * alpha / 2))) ** (1 / (2 - alpha))
        found = [x for x in modes if x.label.split(" + ")[0].endswith(f"rail, {direction}")]
        assert len(found) == len(WHEELS), direction
        for x in found:
            assert x.frequency_hz == pytest.approx(r / (2 * math.pi), rel=0.01)
            assert x.damping_ratio == pytest.approx(zeta, rel=0.05)


def test_static_deflection_under_a_load_is_load_over_k0():
    """A constant load F on a rail mass, integrated in time with the assembled equations of
    the rail and its arms: once the arms have relaxed (several of the slowest τ) the rail rests
    at F/k₀, k₀ the chain's static stiffness; the arms carry no static load."""
    support, model = _elastic()
    j, arms = _rail_and_arms(model, 0, 1)
    idx = [j] + arms
    M, C, K = (a[np.ix_(idx, idx)] for a in (model.M, model.C, model.K))
    F = 30.0e3
    load = np.zeros(len(idx))
    load[0] = F
    Minv = np.linalg.inv(M)
    n = len(idx)

    def rhs(t, y):
        return np.concatenate([y[n:], Minv @ (load - K @ y[:n] - C @ y[n:])])

    tau_max = max(model.M[s, s] / model.C[s, s] for s in arms)
    sol = scipy.integrate.solve_ivp(rhs, (0.0, 12 * tau_max), np.zeros(2 * n), method="LSODA", rtol=1e-8, atol=1e-14)
    k0 = support_chain(support.vertical_stiffness, ETA, P.hysteretic_band_hz, P.hysteretic_arms).k0
    assert sol.y[0, -1] == pytest.approx(F / k0, rel=1e-4)
    assert F / k0 > F / support.vertical_stiffness * 1.2   # softer than the stated stiffness statically
    assert np.abs(sol.y[n + 1:, -1]).max() * min(model.M[s, s] for s in arms) < 1e-4 * F   # arm forces k w ≈ 0


def test_arms_are_internal_coordinates_like_the_rubbers():
    """The support's arms are listed with the rubber's: no stiffness, no load, no rim motion,
    left free in the kernel (bounded 0), mass matrix positive definite."""
    inputs = kernel_inputs(CaseModel(track={"support": "elastic"}))
    model = inputs.model
    bare = model_from_case(CaseModel())
    new = model.internal_dofs[len(bare.internal_dofs):]
    assert len(new) == 8 * P.hysteretic_arms
    assert model.arm_groups[len(bare.internal_dofs):] == ("track_support",) * len(new)
    assert np.all(model.K[new] == 0.0) and np.all(model.f_const[new] == 0.0)
    assert np.all(model.rim_map[:, :, new] == 0.0)
    assert np.all(inputs.structure.bounded[new] == 0.0)
    assert np.linalg.eigvalsh(model.M).min() > 0.0


def test_viscous_support_is_the_dashpot():
    """``viscous``: the stated spring and dashpot per rail coordinate, no arms."""
    support, model = _elastic("viscous")
    assert len(model.internal_dofs) == len(model_from_case(CaseModel()).internal_dofs)
    j = int(rail_dofs(model)[1, 1])
    assert model.K[j, j] == support.vertical_stiffness and model.C[j, j] == support.vertical_damping


@pytest.mark.parametrize("overrides, message", [
    (["track.support_damping_vertical_n_s_per_m=3.5e4"],
     r"--set track.support_damping_vertical_n_s_per_m=3.5e4: track.support_damping_vertical_n_s_per_m: applies "
     r"only with track.support_damping_model: viscous"),
    (["track.support_damping_model=viscous", "track.support_loss_factor=0.2"],
     r"track.support_loss_factor: applies only with track.support_damping_model: hysteretic"),
    (["track.support_loss_factor=0.75"], r"track.support_loss_factor: Input should be less than or equal to 0.5"),
    (["track.support_damping_model=maxwell"],
     r"track.support_damping_model: 'maxwell' is not allowed; allowed: hysteretic, viscous"),
])
def test_support_damping_keys_that_would_act_on_nothing_are_refused(overrides, message):
    with pytest.raises(ScenarioError, match=message) as info:
        load_scenario("scenarios/r60.yaml", ["track.support=elastic", *overrides])
    assert "\n" not in str(info.value)


def test_damping_keys_are_accepted_where_some_case_uses_them():
    """A sweep over the damping model uses the dashpot values in its viscous case; on a rigid
    track the support keys act on nothing and are accepted as before (and stay out of the id)."""
    from tramwear_cli.scenario.loader import scenario_from_dict

    raw = {"name": "s", "base": {"track": {"support": "elastic", "support_damping_vertical_n_s_per_m": 3.5e4}},
           "sweep": {"track.support_damping_model": ["hysteretic", "viscous"]}}
    cases = scenario_from_dict(raw).cases()
    assert [c.data["track"]["support_damping_model"] for c in cases] == ["hysteretic", "viscous"]
    rigid = load_scenario("scenarios/r60.yaml", ["track.support_damping_vertical_n_s_per_m=3.5e4"]).cases()[0]
    assert rigid.case_id == load_scenario("scenarios/r60.yaml").cases()[0].case_id
