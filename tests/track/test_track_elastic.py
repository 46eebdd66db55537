"""Optional elastic track (``track.support: elastic``): rail masses as coordinates of q.

References: Hetényi's infinite beam on an elastic foundation for the derived point support;
√(k/m)/2π for an isolated rail mass on its support; F/k for the static rail deflection; and
the rigid default leaving the kernel's inputs exactly as they were.
"""

import math

import numpy as np
from threadpoolctl import threadpool_limits
import pytest

from tramwear_cli.linear.modes import in_curve_modes
from tramwear_cli.scenario import ScenarioError, load_scenario
from tramwear_cli.scenario.schema import CaseModel
from tramwear_cli.simulation import layout as L
from tramwear_cli.simulation.setup import kernel_inputs, structure_of
from tramwear_cli.simulation.vehicle_case import model_from_case
from tramwear_cli.track.elastic import rail_dofs, rail_labels, with_rail_masses
from tramwear_cli.track.support import EMBEDDED_TRACK, BeamOnFoundation, support_of
from tramwear_cli.wheels import WHEELS

ELASTIC = {"support": "elastic"}
VISCOUS = {"support": "elastic", "support_damping_model": "viscous"}


def test_rigid_default_adds_nothing_to_the_kernel_inputs():
    """The rigid default builds the same model and the same Structure arrays as the vehicle
    model alone (the kernel then computes the same bits: its rail terms subtract zeros)."""
    case = CaseModel()
    assert case.track.support == "rigid"
    inputs = kernel_inputs(case)
    model = model_from_case(case)
    assert inputs.model is model
    assert np.all(inputs.structure.rail_dof == -1) and np.all(inputs.structure.rail_inv_mass == 0.0)
    with threadpool_limits(limits=1):   # as kernel_inputs builds it: the same bits in every process
        bare = structure_of(model, case.track.curve_radius_m)
    for name in ("a0", "AK", "AC", "Bw", "rim_map", "bounded"):
        assert np.array_equal(getattr(inputs.structure, name), getattr(bare, name))


def test_support_values_do_not_act_on_a_rigid_track():
    soft = CaseModel(track={"rail_mass_vertical_kg": 500.0, "support_stiffness_vertical_n_per_m": 1e6})
    a, b = kernel_inputs(CaseModel()), kernel_inputs(soft)
    assert a.model.n_dof == b.model.n_dof
    assert np.array_equal(a.structure.AK, b.structure.AK) and np.array_equal(a.structure.AC, b.structure.AC)


def test_point_support_matches_the_beam_on_elastic_foundation():
    """The infinite Euler beam on a Winkler foundation has the point receptance
    α(ω) = 1/(8 EI γ³), γ = ((k_f − m'ω²)/4EI)^¼ (Hetényi 1946): its static stiffness is k
    and its dynamic stiffness falls like k − mω² at low frequency."""
    beam = BeamOnFoundation(210e9 * 3.2e-5, 59.75, 30e6, 0.0)
    m, k, _ = beam.point_support()

    def dynamic_stiffness(omega):
        gamma = ((beam.foundation_modulus - beam.mass_per_length * omega**2) / (4 * beam.bending_stiffness)) ** 0.25
        return 8 * beam.bending_stiffness * gamma**3

    assert k == pytest.approx(dynamic_stiffness(0.0), rel=1e-12)
    omega = 2 * math.pi * 5.0   # ω²m'/k_f ≈ 2e-3: the first-order term dominates
    assert (dynamic_stiffness(0.0) - dynamic_stiffness(omega)) / omega**2 == pytest.approx(m, rel=2e-3)


def test_schema_defaults_are_the_embedded_track_values():
    t = CaseModel().track
    s = EMBEDDED_TRACK
    assert t.support_damping_model == "hysteretic"
    assert t.support_loss_factor == 0.75 * 0.25   # ¾ η of the embedding compound (point_support)
    for value, ref in ((t.rail_mass_vertical_kg, s.vertical_mass), (t.rail_mass_lateral_kg, s.lateral_mass),
                       (t.support_stiffness_vertical_n_per_m, s.vertical_stiffness),
                       (t.support_stiffness_lateral_n_per_m, s.lateral_stiffness),
                       (t.support_damping_vertical_n_s_per_m, s.vertical_damping),
                       (t.support_damping_lateral_n_s_per_m, s.lateral_damping)):
        assert value == pytest.approx(ref, rel=0.03)


def test_isolated_rail_mass_mode_is_sqrt_k_over_m():
    """Without the contact the rail masses are decoupled from the vehicle: each is a mass on
    its spring and dashpot (``viscous``), a mode at |s| = √(k/m) labelled with its wheel and
    direction."""
    track = CaseModel(track=VISCOUS).track
    sup = support_of(track)
    model = with_rail_masses(model_from_case(CaseModel()), sup)
    Minv = np.linalg.inv(model.M)
    modes = in_curve_modes(model, -Minv @ model.K, -Minv @ model.C)
    for direction, m, k, c in (("vertical", sup.vertical_mass, sup.vertical_stiffness, sup.vertical_damping),
                               ("lateral", sup.lateral_mass, sup.lateral_stiffness, sup.lateral_damping)):
        # Four equal rails: the eigenvectors of the fourfold mode may mix the wheels, so the
        # labels name one or more rails.
        found = [x for x in modes if x.label.split(" + ")[0].endswith(f"rail, {direction}")]
        assert len(found) == len(WHEELS), direction
        for x in found:
            assert x.frequency_hz == pytest.approx(math.sqrt(k / m) / (2 * math.pi), rel=1e-9)
            assert x.damping_ratio == pytest.approx(c / (2 * math.sqrt(k * m)), rel=1e-9)


@pytest.mark.parametrize("track, n_arms", [(VISCOUS, 0), (ELASTIC, 8 * 3)])
def test_elastic_track_appends_two_coordinates_per_wheel(track, n_arms):
    """Two rail coordinates per wheel, then (hysteretic support) three Maxwell arms each."""
    inputs = kernel_inputs(CaseModel(track=track))
    bare = model_from_case(CaseModel())
    model = inputs.model
    assert model.n_dof == bare.n_dof + 8 + n_arms
    assert len(model.internal_dofs) == len(bare.internal_dofs) + n_arms
    dofs = rail_dofs(model)
    assert np.array_equal(dofs, np.arange(bare.n_dof, bare.n_dof + 8).reshape(4, 2))
    assert np.array_equal(inputs.structure.rail_dof, dofs)
    assert model.dof_labels[dofs[0, 1]] == rail_labels("front_outer")[1] == "front_outer.rail.z"
    assert np.all(inputs.structure.bounded[dofs.ravel()] == 1.0)
    assert inputs.structure.rail_inv_mass[0, 1] == pytest.approx(1.0 / CaseModel().track.rail_mass_vertical_kg)


def test_bad_support_value_is_one_line_naming_key_and_choices():
    with pytest.raises(ScenarioError, match=r"track\.support: 'soft' is not allowed; allowed: rigid, elastic") as info:
        load_scenario("scenarios/smoke.yaml", ["track.support=soft"])
    assert "\n" not in str(info.value)
    with pytest.raises(ScenarioError, match=r"track\.rail_mass_vertical_kg"):
        load_scenario("scenarios/smoke.yaml", ["track.rail_mass_vertical_kg=-1"])


@pytest.mark.slow
@pytest.mark.parametrize("track", [VISCOUS, ELASTIC])
def test_settled_rail_deflection_is_load_over_stiffness(track):
    """At the settled curving state each rail mass is deflected by the wheel's contact force
    over its static support stiffness, vertically and laterally (static equilibrium of the
    rail): the stated k with dashpots, the chain's k₀ with the hysteretic support (its Maxwell
    arms carry no static load)."""
    from tramwear_cli.linear.steady import accelerations
    from tramwear_cli.units.settle import steady_curving_state
    from tramwear_cli.track.elastic import support_chain
    from tramwear_cli.vehicle import DEFAULT_PARAMETERS as P

    case = CaseModel(track=track)
    inputs = kernel_inputs(case)
    q, v, steady = steady_curving_state(inputs)
    assert steady
    accelerations(inputs, q, v)    # fills the workspace's patches at (q, v)
    sup = support_of(case.track)
    if sup.damping_model == "hysteretic":
        static = lambda k: support_chain(k, sup.loss_factor, P.hysteretic_band_hz, P.hysteretic_arms).k0  # noqa: E731
    else:
        static = lambda k: k  # noqa: E731
    k_vertical, k_lateral = static(sup.vertical_stiffness), static(sup.lateral_stiffness)
    ws = inputs.workspace
    for w in range(4):
        lateral = vertical = 0.0
        for k in range(ws.n_patches[w]):
            p = ws.patches[w, k]
            # Force of the rail on the wheel (track frame) from the patch's normal and creep forces.
            side = inputs.structure.side[w]
            d, fy, normal = p[L.K_DELTA], p[L.K_FY], p[L.K_NORMAL]
            lateral += fy * math.cos(d) - normal * side * math.sin(d)
            vertical += fy * side * math.sin(d) + normal * math.cos(d)
        j_y, j_z = inputs.structure.rail_dof[w]
        assert q[j_z] == pytest.approx(-vertical / k_vertical, rel=1e-4)
        assert q[j_y] == pytest.approx(-lateral / k_lateral, rel=1e-3, abs=1e-9)
        assert vertical / k_vertical > 3e-4   # 0.8–1.2 mm under a tram wheel


def test_rigid_track_keeps_its_case_id():
    """Stores written before the elastic track existed keep their case ids: the support keys
    stay out of the id on a rigid track (where they act on nothing), and enter it when elastic."""
    plain = load_scenario("scenarios/r60.yaml").cases()[0].case_id
    assert plain == load_scenario("scenarios/r60.yaml", ["track.rail_mass_vertical_kg=500"]).cases()[0].case_id
    elastic = load_scenario("scenarios/r60.yaml", ["track.support=elastic"]).cases()[0].case_id
    heavier = load_scenario("scenarios/r60.yaml", ["track.support=elastic", "track.rail_mass_vertical_kg=500"])
    viscous = load_scenario("scenarios/r60.yaml", ["track.support=elastic", "track.support_damping_model=viscous"])
    assert len({plain, elastic, heavier.cases()[0].case_id, viscous.cases()[0].case_id}) == 4
    # The dashpot support is the elastic track of before track.support_damping_model existed
    # (same bits): it keeps that id, the one the code gave r60 on the elastic track at 6fdc0be,
    # with the wear evaluated every step, the explicit step of 4e-5 s, the rest start and two
    # revolutions and the wear of every wheel as then (solver.wear_sample_mm: 0, solver.time_step_s: 4e-5,
    # solver.contact_damping: explicit, solver.unit_start: rest, solver.revolutions: 2,
    # solver.wear_wheels: all; same bits too).
    old_bits = load_scenario("scenarios/r60.yaml", ["track.support=elastic", "track.support_damping_model=viscous",
                                                     "solver.wear_sample_mm=0", "solver.time_step_s=4e-5",
                                                     "solver.contact_damping=explicit", "solver.unit_start=rest",
                                                     "solver.revolutions=2", "solver.wear_wheels=all"])
    assert old_bits.cases()[0].case_id == "95a87a0651ee"
