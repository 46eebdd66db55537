"""``tramwear contact --plot`` (issue 14 point 5): each wheel drawn at its settled lateral shift
and roll, so that its contact points lie on the rail's. Checked against the contact search
itself: a rolled, shifted wheel in two-point contact."""

import numpy as np
import pytest

from tramwear_cli.contact import contact_tables, search_contact, touch_point
from tramwear_cli.profiles import load_rail_profile, load_wheel_profile
from tramwear_cli.simulation.contact_plot import placed_wheel, plot_contact_patches


def two_point_contact(roll):
    """Patches of the baseline wheel on Ri60N at the shift where the kinematic contact jumps
    from the tread to the flange (both touch there), pressed 30 µm: (wheel, rail, patches, u)."""
    wheel, rail = load_wheel_profile("baseline"), load_rail_profile("ri60n")
    tables = contact_tables(wheel, rail)
    u = next(u for u in np.arange(0.0, 15e-3, 1e-5) if touch_point(tables, u, roll).s_wheel < -0.02)
    patches = search_contact(tables, u, touch_point(tables, u, roll).dz - 30e-6, roll)
    assert len(patches) == 2
    return wheel, rail, [{"y_wheel_mm": 1e3 * p.s_wheel, "y_rail_mm": 1e3 * p.s_rail,
                          "normal_force_n": 1e9 * p.penetration, "contact_angle_deg": np.degrees(p.contact_angle)}
                         for p in patches], u


@pytest.mark.parametrize("roll", [0.0, -0.012, 0.012])
def test_both_contact_points_of_the_placed_wheel_lie_on_the_rail(roll):
    wheel, rail, patches, u = two_point_contact(roll)
    (s, z), points = placed_wheel(wheel, rail, patches, {"u_mm": 1e3 * u, "dz_mm": 0.0, "roll_mrad": 1e3 * roll})
    for p, (ps, pz) in zip(patches, points):
        assert ps == pytest.approx(p["y_rail_mm"], abs=0.05)
        z_rail = 1e3 * np.interp(1e-3 * p["y_rail_mm"], rail.s, rail.value)
        assert pz == pytest.approx(z_rail, abs=0.05)      # the penetration: tens of micrometres
    # the drawn profile passes through its contact points
    for ps, pz in points:
        assert np.interp(ps, s, z) == pytest.approx(pz, abs=0.02)


def test_wrong_roll_would_not_meet():
    """The check above is sharp: drawing the wheel without its roll misses the second point."""
    wheel, rail, patches, _ = two_point_contact(-0.012)
    _, points = placed_wheel(wheel, rail, patches, {"u_mm": 5.6, "dz_mm": 0.0, "roll_mrad": 0.0})
    misses = [abs(pz - 1e3 * np.interp(1e-3 * p["y_rail_mm"], rail.s, rail.value)) for p, (_, pz) in zip(patches, points)]
    assert max(misses) > 0.2


def test_figure_title_names_the_case_and_labels_stay_off_the_axes_area():
    wheel, rail, patches, _ = two_point_contact(0.0)
    case = {"track": {"curve_radius_m": 60.0, "cant_mm": 0.0}, "operation": {"speed_mps": 6.245},
            "vehicle": {"flexibility": "D", "wheelset": "irw", "axle_stiffness_factor": 1.0},
            "contact": {"friction": "I", "wheel_profile": "baseline", "rail_profile": "ri60n"},
            "excitation": {"amplitude_m": 1e-6}}
    place = {"u_mm": 5.6, "dz_mm": 0.0, "roll_mrad": 0.0, "yaw_mrad": 0.0}
    result = {"case_id": "abc", "angle_of_attack_mrad": {"front_bridge": -24.6, "rear_bridge": 5.4},
              "wheels": [{"wheel": w, "patches": patches} for w in ("front_outer", "front_inner", "rear_outer",
                                                                   "rear_inner")],
              "placement": [place] * 4}
    fig = plot_contact_patches(case, result)
    assert "R = 60 m, v = 22.5 km/h, configuration D, IRW, friction I" in fig.get_suptitle()
    for ax in fig.axes:
        assert all(t.get_text().isdigit() for t in ax.texts)   # only the patch numbers; data in the title
        assert "1: " in ax.get_title(loc="left") and "u = +5.60 mm" in ax.get_title(loc="left")


@pytest.mark.slow
def test_contact_command_places_every_settled_wheel_on_its_rail(tmp_path):
    """The real command on the smoke case: every patch of the settled state meets the rail."""
    import json
    from pathlib import Path

    from typer.testing import CliRunner

    from tramwear_cli.cli import app

    scenario = Path(__file__).resolve().parents[2] / "scenarios" / "smoke.yaml"
    result = CliRunner().invoke(app, ["contact", str(scenario), "--json", "--plot", str(tmp_path / "c.png")])
    assert result.exit_code == 0, result.output
    (case,) = json.loads(result.output[: result.output.rindex("]") + 1])
    assert (tmp_path / "c.png").stat().st_size > 20_000
    wheel, rail = load_wheel_profile("baseline"), load_rail_profile("ri60n")
    for entry, place in zip(case["wheels"], case["placement"]):
        _, points = placed_wheel(wheel, rail, entry["patches"], place)
        for p, (ps, pz) in zip(entry["patches"], points):
            # the vertical overlap is the Hertz approach / cos(contact angle): ~0.15 mm on the flange
            overlap = 0.06 / np.cos(np.radians(p["contact_angle_deg"]))
            assert ps == pytest.approx(p["y_rail_mm"], abs=0.1)
            assert pz == pytest.approx(1e3 * np.interp(1e-3 * p["y_rail_mm"], rail.s, rail.value), abs=overlap)
