"""Linearised contact (Hertz) and the vehicle-on-track modes."""

import math

import numpy as np
import pytest

from tramwear_cli.track.speed import curving_speed_mps
from tramwear_cli.vehicle import DEFAULT_PARAMETERS as P
from tramwear_cli.vehicle import build_vehicle_model, default_contact_stiffness, hertz_contact, vehicle_modes

V60 = curving_speed_mps(60.0)


def build(config, wheelset="irw", params=P):
    return build_vehicle_model(params, flexibility=config, wheelset=wheelset, axle_stiffness_factor=1.0,
                               speed_mps=V60, curve_radius_m=60.0)


@pytest.mark.parametrize(
    "A, B, N, nu, a_mm, b_mm, delta_um",
    [
        (1 / 0.66, 1 / 0.60, 40e3, 0.28, 4.4996, 4.2226, 60.39),  # docs/references.md §1.5 test vector 2
        (1 / 0.68, 1 / 0.16, 50e3, 0.30, 5.916, 2.274, 83.79),  # test vector 3
    ],
)
def test_hertz_against_reference_vectors(A, B, N, nu, a_mm, b_mm, delta_um):
    delta, a, b = hertz_contact(A, B, N, 210e9, nu)
    assert a * 1e3 == pytest.approx(a_mm, rel=2e-4)
    assert b * 1e3 == pytest.approx(b_mm, rel=2e-4)
    assert delta * 1e6 == pytest.approx(delta_um, rel=2e-4)


def test_hertz_sphere_limit():
    # Equal curvatures: a³ = 3NR/(4E*), δ = a²/R (docs/references.md §1.3), R = 1/(2A).
    R, N = 0.3, 30e3
    e_star = 210e9 / (2 * (1 - 0.3**2))
    delta, a, b = hertz_contact(1 / (2 * R), 1 / (2 * R), N)
    a_ref = (3 * N * R / (4 * e_star)) ** (1 / 3)
    assert a == pytest.approx(a_ref, rel=1e-6) and b == pytest.approx(a_ref, rel=1e-6)
    assert delta == pytest.approx(a_ref**2 / R, rel=1e-6)


def test_contact_stiffness_is_the_hertz_tangent():
    m = build("D")
    cs = default_contact_stiffness(m)
    N = m.wheel_static_load
    A, B = 1 / (2 * m.r0), 1 / (2 * 0.3)
    d_plus = hertz_contact(A, B, 1.001 * N)[0]
    d_minus = hertz_contact(A, B, 0.999 * N)[0]
    assert cs.vertical == pytest.approx(0.002 * N / (d_plus - d_minus), rel=1e-5)
    assert 0.9e9 < cs.vertical < 1.2e9 and 0.5e9 < cs.lateral < 1.2e9


def _first(modes, coordinate):
    return next(m for m in modes if m.coordinate.endswith(coordinate))


@pytest.mark.parametrize("config", ["A", "B", "C", "D"])
def test_vehicle_on_track_modes_are_plausible(config):
    modes = vehicle_modes(build(config))
    assert all(m.damping_ratio >= 0.0 for m in modes)
    freqs = [m.frequency_hz for m in modes]
    assert freqs == sorted(freqs)
    assert 1.0 < _first(modes, "carbody.z").frequency_hz < 2.0  # car-body bounce (docs/tram_data.md §12.5: ≈ 1.8 Hz)
    assert 0.7 < _first(modes, "carbody.y").frequency_hz < 1.5
    assert 1.5 < _first(modes, "carbody.pitch").frequency_hz < 2.5
    assert 12.0 < _first(modes, "frame.z").frequency_hz < 16.0  # bogie bounce ≈ 14 Hz (docs/tram_data.md §12.5)
    assert max(freqs) < 1500.0  # wheel-on-Hertz modes are the highest


def _rubber_vertical(modes):
    """In-contact modes of the unsprung mass (bridge + hubs) on the radial rubber: rubber strain
    dominant, motion a bounce/roll/bending of the bridge (the rim is held by the rail)."""
    return [m.frequency_hz for m in modes
            if m.spring == "rubber" and m.spring_share > 0.8 and "_bridge." in m.coordinate]


def test_rim_on_rubber_modes_in_documented_range():
    b = _rubber_vertical(vehicle_modes(build("B")))
    d = _rubber_vertical(vehicle_modes(build("D")))
    assert len(b) == 4 and len(d) == 8  # bounce + roll per bridge; D splits them with the bending modes
    assert all(100.0 <= f <= 130.0 for f in b), b  # docs/vehicle_model.md §5: B 100–130 Hz
    assert all(90.0 <= f <= 140.0 for f in d), d  # D 90–140 Hz
    for config in ("A", "C"):
        assert not any(m.spring == "rubber" for m in vehicle_modes(build(config)))


def test_free_rim_modes_lie_above_the_in_contact_ones():
    # Free-rim picture (no contact): rim on rubber with the hub side much heavier, ≈ √(k_r/m_rim).
    modes = vehicle_modes(build("D"), with_contact=False)
    rim_z = [m.frequency_hz for m in modes if m.coordinate.endswith(".rim.z")]
    f_free = math.sqrt(P.rubber_radial_stiffness / P.rim_mass) / (2 * math.pi)
    assert rim_z and all(f_free <= f <= 1.3 * f_free for f in rim_z)


@pytest.mark.parametrize("config", ["C", "D"])
def test_flexible_bridge_modes_appear_in_the_vehicle(config):
    modes = vehicle_modes(build(config))
    assert any(m.coordinate.endswith(".mode1") for m in modes)
    assert any(m.coordinate.endswith(".mode2") for m in modes)
    rigid = vehicle_modes(build("A" if config == "C" else "B"))
    assert not any(".mode" in m.coordinate for m in rigid)


def test_undamped_and_damped_frequencies_agree_for_light_damping():
    # Viscous rubber: the undamped problem is the damped one without C. Car-body bounce is
    # lightly damped (≈ 6 %): both give nearly the same frequency.
    m = build("D", params=P.with_(rubber_damping_model="viscous"))
    f_d = _first(vehicle_modes(m), "carbody.z").frequency_hz
    f_u = _first(vehicle_modes(m, damped=False), "carbody.z").frequency_hz
    assert f_d == pytest.approx(f_u, rel=0.02)
    # Hysteretic rubber: the undamped problem has every rubber element at its stated stiffness,
    # which is its storage stiffness at the reference frequency; the rim yaw mode lies at the
    # tilt reference (80 Hz), so both problems agree there.
    m = build("D")
    undamped = vehicle_modes(m, damped=False)
    f_d = _first(vehicle_modes(m), "rim.yaw").frequency_hz
    assert f_d == pytest.approx(_first(undamped, "rim.yaw").frequency_hz, rel=0.01)
    assert len(undamped) == len(m.structural_dofs) - 4  # all but the four free spins
