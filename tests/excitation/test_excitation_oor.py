"""OOR files: both formats, the Fourier convention, and the checks with file:line errors."""

import math

import numpy as np
import pytest

from tramwear_cli.excitation import OorFileError, read_oor_file, write_spectrum_file
from tramwear_cli.etc import fourier_coefficient

ROOT = __import__("pathlib").Path(__file__).resolve().parents[2]


def trace(tmp_path, n=72, harmonics=((5, 2.0, 30.0), (17, 0.5, -100.0)), closing=False, header=True):
    deg = np.arange(n + (1 if closing else 0)) * 360.0 / n
    dev = sum(a * np.cos(o * np.radians(deg) + np.radians(p)) for o, a, p in harmonics) + 3.0
    path = tmp_path / "trace.csv"
    lines = ["# a trace", "angle_deg, dr_um"] if header else []
    path.write_text("\n".join(lines + [f"{a:.6f}, {d:.12f}  # sample" for a, d in zip(deg, dev)]) + "\n")
    return path


def test_trace_gives_the_harmonics_it_was_built_from(tmp_path):
    spectrum = read_oor_file(trace(tmp_path))
    assert spectrum.max_resolved_order == 35
    assert spectrum.amplitude_of(5) == pytest.approx(2e-6, rel=1e-9)
    assert spectrum.amplitude_of(17) == pytest.approx(0.5e-6, rel=1e-9)
    assert math.degrees(spectrum.phases_rad[spectrum.orders == 17][0]) == pytest.approx(-100.0, abs=1e-7)
    others = [spectrum.amplitude_of(o) for o in range(1, 36) if o not in (5, 17)]
    assert max(others) < 1e-15  # the mean (3 µm) is order 0, not an OOR


def test_phase_convention_matches_the_etc_fourier_coefficient(tmp_path):
    # (1/π)∫Δr e^{-iθβ}dβ = A e^{iφ}: the same complex number as tramwear_cli.etc
    spectrum = read_oor_file(trace(tmp_path, n=720))
    beta = 2 * np.pi * (np.arange(720) + 0.5) / 720
    coeff = fourier_coefficient(spectrum.deviation(beta), 17)
    assert coeff == pytest.approx(spectrum.coefficients()[16], rel=1e-9)


def test_closing_sample_is_allowed_when_it_repeats_the_first(tmp_path):
    assert read_oor_file(trace(tmp_path, closing=True)).amplitude_of(5) == pytest.approx(2e-6, rel=1e-9)


def test_spectrum_file_round_trip(tmp_path):
    path = tmp_path / "spec.txt"
    path.write_text("# order amp phase\n17; 1.5; 270\n5 0.25 -30\n")
    spectrum = read_oor_file(path)
    assert spectrum.orders.tolist() == [5, 17]
    write_spectrum_file(tmp_path / "again.txt", spectrum, header="copy")
    again = read_oor_file(tmp_path / "again.txt")
    assert np.allclose(again.coefficients(), spectrum.coefficients(), rtol=1e-8)


@pytest.mark.parametrize("body, message", [
    ("0 1\n10 2\n20 nan\n", "3: NaN or infinite value"),
    ("0 1 2\n10 2\n", "2: 2 columns, but line 1 has 3"),
    ("0 1 2 3\n", "1: expected 2 columns"),
    ("0 1\n10 x\n", "2: not a number"),
    ("".join(f"{a} 0\n" for a in (0, 45, 90, 135, 180, 225, 270, 300)), "8: samples must be evenly spaced"),
    ("".join(f"{a} 0\n" for a in (0, 90, 180, 270)), "only 4 samples"),
    ("".join(f"{a * 45} {a}\n" for a in range(9)), "9: the trace is not periodic"),
    ("".join(f"{a * 45} {a}\n" for a in range(8)), "8: the trace is not periodic: it ends at 7"),
    ("0 1\n20 1\n10 1\n", "3: angles must increase"),
    ("5.5 1 0\n", "1: order 5.5 must be an integer"),
    ("5 -1 0\n", "1: amplitude -1 µm must be >= 0"),
    ("5 1 0\n5 2 0\n", "2: order 5 repeats line 1"),
    ("# nothing\n", "no data lines"),
])
def test_bad_files_name_file_and_line(tmp_path, body, message):
    path = tmp_path / "bad.csv"
    path.write_text(body)
    with pytest.raises(OorFileError, match=None) as info:
        read_oor_file(path)
    assert str(info.value).startswith(str(path))
    assert message in str(info.value)


def test_orders_beyond_the_trace_resolution_are_refused(tmp_path):
    spectrum = read_oor_file(trace(tmp_path, n=72))
    spectrum.check_orders([1, 35])
    with pytest.raises(OorFileError, match="order 45 is not resolved by this trace: it resolves orders up to 35; "
                                           "order 45 needs at least 91 samples"):
        spectrum.check_orders(range(1, 46))


def test_shipped_example_is_labelled_synthetic_and_resolves_the_etc_orders():
    path = ROOT / "examples" / "oor_front_inner_synthetic.csv"
    assert "SYNTHETIC" in path.read_text().splitlines()[0]
    spectrum = read_oor_file(path)
    spectrum.check_orders(range(1, 46))
    assert spectrum.amplitude_of(17) == pytest.approx(1.2e-6, rel=0.05)


def test_scenario_key_maps_wheels_to_files_relative_to_the_scenario(tmp_path):
    from tramwear_cli.scenario import ScenarioError, scenario_from_dict

    path = trace(tmp_path)

    def load(files):
        raw = {"name": "o", "base": {"excitation": {"oor_file": files}}}
        return scenario_from_dict(raw, source="o.yaml", base_dir=tmp_path).cases()[0]

    case = load({"front_inner": path.name})
    assert case.to_dict()["excitation"]["oor_file"] == {"front_inner": str(path.resolve())}
    assert case.case_id == load({}).case_id  # the ETC units do not use the measured OOR
    with pytest.raises(ScenarioError, match="o.yaml: base.excitation.oor_file: wheel 'inner' is not allowed"):
        load({"inner": path.name})
    with pytest.raises(ScenarioError, match=r"base.excitation.oor_file.front_outer: no such OOR file 'x.csv'"):
        load({"front_outer": "x.csv"})
    (tmp_path / "bad.csv").write_text("0 1\n10 nan\n")
    with pytest.raises(ScenarioError, match=r"base.excitation.oor_file.front_outer: .*bad.csv:2: NaN"):
        load({"front_outer": "bad.csv"})
