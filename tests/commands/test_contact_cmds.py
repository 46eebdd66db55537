"""The ``creep`` and ``profiles`` commands: data they plot, files they write, user errors."""

import numpy as np
from typer.testing import CliRunner

from tramwear_cli.cli import app
from tramwear_cli.contact.studies import creep_curves, loaded_contacts, typical_tread_patch
from tramwear_cli.contact import FRICTION_VARIANTS, contact_tables
from tramwear_cli.profiles import load_rail_profile, load_wheel_profile

runner = CliRunner()


def test_creep_data_shapes_and_physics():
    """Variants I/II peak near mu0 and fall (Polach's law); III/IV have a lower initial slope;
    the matched FASTSIM follows Polach within 2.5 %."""
    d = creep_curves(creepages=np.array([0.0, 2e-4, 5e-3, 0.3]))
    c = d["curves"]
    assert d["a"] > d["b"] > 0 and 40e3 < d["normal_force"] < 50e3
    for name in ("I", "II"):
        f = c[name]["main"]
        assert f[0] == 0.0 and f[2] > f[3]
        assert f[2] <= FRICTION_VARIANTS[name].mu0 * 1.001
    assert c["III"]["main"][1] < 0.3 * c["II"]["main"][1]
    for name in ("III", "IV"):
        np.testing.assert_allclose(c[name]["fastsim_matched"][1:], c[name]["main"][1:], rtol=0.025)


def test_typical_patch():
    A, B, h = typical_tread_patch()
    assert 1.5 < A < 1.6 and B == np.float64(B) and h.a > h.b


def test_loaded_contacts_two_point_beyond_clearance():
    t = contact_tables(load_wheel_profile("baseline"), load_rail_profile("ri60n"))
    assert len(loaded_contacts(t, 0.0)) == 1
    assert len(loaded_contacts(t, 0.0056)) == 2


def test_creep_command_writes_figure(tmp_path):
    out = tmp_path / "c.png"
    res = runner.invoke(app, ["creep", "--variant", "I", "--variant", "IV", "--out", str(out)])
    assert res.exit_code == 0, res.output
    assert out.stat().st_size > 10_000 and "peak -Fy/N" in res.output and "IV:" in res.output


def test_creep_command_rejects_unknown_variant(tmp_path):
    res = runner.invoke(app, ["creep", "--variant", "V", "--out", str(tmp_path / "c.png")])
    assert res.exit_code == 2 and "friction variant 'V' is not allowed; allowed: I, II, III, IV" in res.output


def test_creep_command_suggests_like_the_scenario_loader(tmp_path):
    """Issue 14 point 9: `creep -v ii` and `friction: ii` follow one rule."""
    res = runner.invoke(app, ["creep", "--variant", "ii", "--out", str(tmp_path / "c.png")])
    assert res.exit_code == 2 and "did you mean 'II'?" in res.output and "Traceback" not in res.output
    scenario = tmp_path / "s.yaml"
    scenario.write_text("name: s\nbase:\n  contact: {friction: ii}\n")
    res = runner.invoke(app, ["validate", str(scenario)])
    assert res.exit_code == 2 and "base.contact.friction: 'ii' is not allowed; did you mean 'II'?" in res.output


def test_a_description_of_a_variant_names_the_variant(tmp_path):
    """'dry' is what variant I is called (docs/contact.md): both doors say which name to write."""
    res = runner.invoke(app, ["creep", "--variant", "dry", "--out", str(tmp_path / "c.png")])
    assert res.exit_code == 2 and "'dry' is 'I': write 'I'" in res.output
    scenario = tmp_path / "s.yaml"
    scenario.write_text("name: s\nbase:\n  contact: {friction: Contaminated}\n")
    res = runner.invoke(app, ["validate", str(scenario)])
    assert res.exit_code == 2 and "base.contact.friction: 'Contaminated' is not allowed; 'Contaminated' is 'IV'" in res.output


def test_profiles_command(tmp_path):
    out = tmp_path / "p.png"
    res = runner.invoke(app, ["profiles", "--out", str(out), "--range-mm", "5.5"])
    assert res.exit_code == 0, res.output
    assert out.stat().st_size > 10_000 and "baseline: Delta r(2 mm)" in res.output
    res = runner.invoke(app, ["profiles", "--wheel", "nope", "--out", str(out)])
    assert res.exit_code == 2 and "unknown wheel profile" in res.output
