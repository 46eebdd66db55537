"""Two-column profile files: reading, checks with clear errors, smoothing of measured data."""

import numpy as np
import pytest

from tramwear_cli.contact import contact_tables, search_contact
from tramwear_cli.profiles import load_rail_profile, load_wheel_profile, read_profile_points, write_profile_points


def _write(tmp_path, text, name="p.txt"):
    path = tmp_path / name
    path.write_text(text)
    return path


def test_round_trip_of_the_parametric_wheel(tmp_path):
    """A wheel written at 0.2 mm spacing and read back (smoothed 0.1 mm) matches the
    parametric table: within 1 µm on the tread, 15 µm in the flange root (linear resampling of the 0.2 mm points and the vertical
    Gaussian smoothing biases curved, steep parts by ~sigma^2/2 z''; on the flange tip up to
    ~15 µm vertically), tread slope exact, and the same contact."""
    w = load_wheel_profile("baseline")
    path = tmp_path / "wheel.txt"
    write_profile_points(path, w.s[::2], w.value[::2], header="baseline wheel\ns mm, dr mm")
    f = load_wheel_profile(path)
    assert f.name == "wheel" and f.kind == "wheel" and f.r0 == pytest.approx(0.32)
    s = f.s[(f.s > -0.027) & (f.s < 0.046)]
    np.testing.assert_allclose(f.at(s), w.at(s), atol=1e-6)
    s = f.s[(f.s > -0.037) & (f.s < -0.027)]
    np.testing.assert_allclose(f.at(s), w.at(s), atol=15e-6)
    tread = (f.s > -0.02) & (f.s < 0.045)
    np.testing.assert_allclose(f.d1[tread], -0.05, atol=1e-6)
    rail = load_rail_profile()
    p_ref = search_contact(contact_tables(w, rail), 0.002, -40e-6)
    p_file = search_contact(contact_tables(f, rail), 0.002, -40e-6)
    assert len(p_ref) == len(p_file) == 1
    assert p_file[0].s_wheel == pytest.approx(p_ref[0].s_wheel, abs=1e-4)
    assert p_file[0].penetration == pytest.approx(p_ref[0].penetration, rel=0.02)


def test_smoothing_of_noisy_measurement(tmp_path):
    """0.5 µm noise on a rail measured every 0.1 mm: smoothed crown curvature within 10 %."""
    r = load_rail_profile()
    rng = np.random.default_rng(3)
    noisy = r.value + rng.normal(0.0, 0.5e-6, len(r.value))
    path = tmp_path / "rail.csv"
    path.write_text("# measured rail\n" + "\n".join(f"{a * 1e3:.5f}, {b * 1e3:.6f}" for a, b in zip(r.s, noisy)))
    f = load_rail_profile(path, smoothing=1.0e-3)
    k0 = np.argmin(np.abs(f.s))
    assert -f.d2[k0] == pytest.approx(1 / 0.3, rel=0.1)
    assert f.d1[k0] == pytest.approx(0.05, abs=2e-3)


def test_decreasing_lateral_coordinate_is_reversed(tmp_path):
    s = np.linspace(0.01, -0.01, 21)
    path = _write(tmp_path, "\n".join(f"{a * 1e3} {a * 50}" for a in s))
    s_m, v_m = read_profile_points(path)
    assert (np.diff(s_m) > 0).all() and v_m[0] == pytest.approx(-0.01 * 50 / 1e3)


@pytest.mark.parametrize("text, match", [
    ("0 0\n1 0.1\n", "only 2 points; a profile needs at least 10"),
    ("\n".join(f"{k} {k * 0.1}" for k in range(12)) + "\n3 0.5\n", r":13: lateral coordinate is not strictly monotone"),
    ("\n".join(f"{k} {k * 0.1}" for k in range(12)) + "\n12 nan\n", r":13: NaN or infinite"),
    ("\n".join(f"{k} {k * 0.1}" for k in range(12)) + "\n12 0.1 5\n", "expected two numbers"),
    ("# header\n" + "\n".join(f"{k} {k * 0.1}" for k in range(12)) + "\n1e x\n", r":14: not a number"),
])
def test_bad_files_give_clear_errors(tmp_path, text, match):
    path = _write(tmp_path, text)
    with pytest.raises(ValueError, match=match) as info:
        read_profile_points(path)
    assert str(path) in str(info.value)


def test_profile_must_contain_the_origin(tmp_path):
    path = _write(tmp_path, "\n".join(f"{k + 1} {k * 0.1}" for k in range(12)))
    with pytest.raises(ValueError, match="must contain s = 0"):
        load_wheel_profile(path)


def test_missing_file():
    with pytest.raises(ValueError, match="unknown wheel profile"):
        load_wheel_profile("/nonexistent/wheel.txt")
