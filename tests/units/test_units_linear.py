"""``units.linear`` (``solver.method: linear``: the unit rows and the stored E(f) curves)
against references outside it, on the R = 60 m linearisation (``r60_linear``,
tests/conftest.py) and on stand-ins.

- The curve's frequencies are orders at the rim's rolling rate: f = V θ / (2π r0)
  (``etc.order_to_frequency_hz``) at the nominal rate V/r0, within 2 % of it at R = 60 m
  (the rims roll at V(1 ± b/R)/r on their own radii).
- The rows carry the columns of ``study.columns`` (``to_arrow`` takes them), the case's speed
  (√(a R) of scenarios/r60.yaml), amplitude, bins and step; the initial deviation is
  A cos(θβ) at the bin centres, and the wear, read as ``tramwear etc`` reads it
  (``etc.evolution_tendency``: Fourier coefficient of the bin averages), gives the
  response's E = −Re Ŵ; the contact statistics are the kernel's records at the state
  (``linear.evaluate``); twice the amplitude doubles the wear and the force swing, not E.
- The stored arrays, written to and read from the settled-state file, give the same
  linearisation; the stored curve is the direct solve's E at its frequencies.
"""

import math
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from tramwear_cli.etc import evolution_tendency
from tramwear_cli.etc.tendency import fourier_coefficient, order_to_frequency_hz
from tramwear_cli.linear.curves import read_curves
from tramwear_cli.linear.evaluate import evaluate
from tramwear_cli.linear.response import harmonic_response
from tramwear_cli.scenario import load_scenario
from tramwear_cli.scenario.schema import CaseModel
from tramwear_cli.simulation import layout as L
from tramwear_cli.study.columns import ROW_COLUMNS, UNIT_SCHEMA, to_arrow
from tramwear_cli.units.linear import (CURVE_STEP_HZ, METHODS, case_arrays, curve_frequencies, is_linear,
                                       linear_rows, linearisation_from)
from tramwear_cli.units.state import SettledState
from tramwear_cli.wheels import WHEELS

R60 = Path(__file__).resolve().parents[2] / "scenarios" / "r60.yaml"


def _case(*overrides):
    return load_scenario(R60, ["solver.method=linear", *overrides]).cases()[0].to_dict()


def test_the_method_is_the_solver_key():
    """``solver.method`` of the scenario decides, for a resolved case dict and a validated case."""
    assert METHODS == ("time", "linear")
    assert is_linear(_case())
    time_case = load_scenario(R60).cases()[0]
    assert not is_linear(time_case.to_dict())
    assert not is_linear(CaseModel.from_resolved(time_case.to_dict()))


@pytest.mark.parametrize("orders, first", [([1, 2, 3], 0.5), ([3, 4, 5, 6, 7], 2.5)])
def test_the_curve_spans_half_an_order_beyond_the_orders(orders, first):
    """At the nominal rolling rate Ω = V/r0 the grid runs from f(θ_min − ½) (not below order
    ½) to f(θ_max + ½), f = Vθ/(2π r0), every 0.1 Hz."""
    speed, r0 = 6.245, 0.32
    lin = SimpleNamespace(rolling_rate=np.full(4, speed / r0))
    f = curve_frequencies(lin, 2, orders)
    assert f[0] == pytest.approx(order_to_frequency_hz(first, speed, r0), rel=1e-12)
    assert np.diff(f) == pytest.approx(np.full(len(f) - 1, CURVE_STEP_HZ), rel=1e-9)
    assert abs(f[-1] - order_to_frequency_hz(max(orders) + 0.5, speed, r0)) <= 0.5 * CURVE_STEP_HZ + 1e-9


def test_the_r60_curves_are_at_the_nominal_rolling_rate_within_the_curve(r60_linear):
    """Each rim's rolling rate at the state is V/r0 within 2 % (b/R = 1.25 % and the rolling
    radii), so are the curve's ends."""
    lin, case = r60_linear.lin, r60_linear.case
    speed, r0 = case["operation"]["speed_mps"], float(r60_linear.inputs.params.r0)
    for w in range(4):
        f = curve_frequencies(lin, w, case["excitation"]["orders"])
        assert f[0] == pytest.approx(order_to_frequency_hz(0.5, speed, r0), rel=0.02)
        assert f[-1] == pytest.approx(order_to_frequency_hz(45.5, speed, r0), rel=0.02)


@pytest.fixture(scope="module")
def rows(r60_linear):
    """Rows of the units (front outer, orders 17, 27) and (front inner, 17, 27)."""
    lin, inputs, case = r60_linear.lin, r60_linear.inputs, r60_linear.case
    return {wheel: linear_rows(lin, inputs, case, wheel, [17, 27], residual_rate=3e-9)
            for wheel in ("front_outer", "front_inner")}


@pytest.mark.parametrize("wheel", ["front_outer", "front_inner"])
def test_the_rows_carry_the_documented_columns_and_the_case(r60_linear, rows, wheel):
    """Against ``study.columns`` (the store's schema: ``to_arrow`` refuses rows that lack a
    column) and the case as the scenario file defines it: four rows per order in the wheel
    order, method linear, nothing integrated, the speed √(0.65 m/s² · 60 m), 1 µm, the
    case's bins and time step, the residual given."""
    case, inputs = r60_linear.case, r60_linear.inputs
    table = rows[wheel]
    arrow = to_arrow(table, "r60-linear")          # the store's typed columns
    assert arrow.schema.names[:len(UNIT_SCHEMA)] == UNIT_SCHEMA.names
    assert set(ROW_COLUMNS) <= set(table.columns)
    assert list(table["wheel"]) == list(WHEELS) * 2
    assert list(table["order"]) == [17] * 4 + [27] * 4
    assert set(table["excited_wheel"]) == {wheel}
    assert set(table["status"]) == {"ok"} and set(table["reason"]) == {""}
    assert set(table["method"]) == {"linear"}
    assert table["revolutions"].isna().all() and (table["sim_time_s"] == 0.0).all()
    assert (table["speed_mps"] == math.sqrt(0.65 * 60.0)).all()      # r60.yaml: v = √(a_lat R)
    assert (table["amplitude_m"] == 1.0e-6).all()
    assert (table["n_bins"] == case["solver"]["circumferential_bins"]).all()
    assert (table["time_step_s"] == inputs.dt).all()   # the step of the inputs the rows were made with
    assert (table["settle_residual_rate"] == 3e-9).all()
    assert all(len(w) == inputs.n_bins for w in table["wear_m"])


@pytest.mark.parametrize("wheel", ["front_outer", "front_inner"])
def test_the_wear_read_by_the_etc_layer_gives_the_response_e(r60_linear, rows, wheel):
    """The excited wheel's ``initial_m`` is A cos(θβ_k) at β_k = 2π(k + ½)/N (zeros on the
    other wheels), and ``etc.evolution_tendency`` of its ``wear_m`` (bin averages) gives the
    harmonic response's Ŵ/Â (complex: phase as well as E = −Re Ŵ; ``linear.response``, with
    the outputs along the motion). Every other wheel's wear carries A times its own
    coefficient Ŵ_m at order θ (``etc.fourier_coefficient`` of the bin averages)."""
    lin, inputs = r60_linear.lin, r60_linear.inputs
    n = inputs.n_bins
    centres = 2 * np.pi * (np.arange(n) + 0.5) / n
    w = WHEELS.index(wheel)
    for order in (17, 27):
        unit = rows[wheel][rows[wheel]["order"] == order]
        excited = unit[unit["wheel"] == wheel].iloc[0]
        assert np.asarray(excited["initial_m"]) == pytest.approx(1e-6 * np.cos(order * centres), abs=1e-18)
        assert all(not np.any(r) for r in unit[unit["wheel"] != wheel]["initial_m"])
        etc = evolution_tendency(excited["wear_m"], excited["initial_m"], order, wear_is_bin_average=True)
        response = harmonic_response(lin, w, float(order), inputs)
        assert etc.wear_coefficient / etc.initial_coefficient == pytest.approx(response.wear[w], rel=1e-9)
        assert etc.evolution_tendency == pytest.approx(response.tendency(w), rel=1e-9)
        assert abs(etc.evolution_tendency) > 1e-3
        for m, name in enumerate(WHEELS):
            if m != w:
                measured = unit[unit["wheel"] == name].iloc[0]["wear_m"]
                coefficient = fourier_coefficient(measured, order, bin_average=True)
                assert coefficient == pytest.approx(1e-6 * response.wear[m], rel=1e-9, abs=1e-24)


@pytest.mark.parametrize("wheel", ["front_outer", "front_inner"])
def test_the_contact_statistics_are_the_kernels_records(r60_linear, rows, wheel):
    """Mean normal force = the wheel's total at the state, creepages, spin and rolling radius
    its patches' means weighted by their normal forces, the patch count theirs: from the
    kernel's records (``evaluate`` at q0, v0). The force swings symmetrically about the mean,
    by A |δN|: on the wheels that run on their tread alone (front inner, rear outer; smooth
    outputs) δN from the Jacobians, (C_q + iωC_v) Q + d, is the rows' δN along the motion
    within 1e-3 (measured 2e-4; on the root-contact wheels they differ by up to 5 %)."""
    lin, inputs = r60_linear.lin, r60_linear.inputs
    _, patches, counts = evaluate(inputs, lin.q0, lin.v0)
    table = rows[wheel]
    for w, name in enumerate(WHEELS):
        rec = patches[w, :counts[w]]
        normal = rec[:, L.K_NORMAL]
        for _, row in table[table["wheel"] == name].iterrows():
            if name in ("front_inner", "rear_outer"):
                jacobians = harmonic_response(lin, WHEELS.index(wheel), float(row["order"]))
                dN = sum(jacobians.Y[lin.out_index(p, "normal_force_n")] for p in lin.patches_of(w))
                swing = row["normal_force_max_n"] - row["normal_force_mean_n"]
                assert swing == pytest.approx(1e-6 * abs(dN), rel=1e-3)
            assert row["normal_force_mean_n"] == pytest.approx(normal.sum(), rel=1e-12)
            assert row["patches_mean"] == row["patches_max"] == counts[w]
            for column, field in (("creepage_x_mean", L.K_XI_X), ("creepage_y_mean", L.K_XI_Y),
                                  ("spin_mean_1pm", L.K_PHI), ("rolling_radius_m", L.K_RADIUS)):
                assert row[column] == pytest.approx(np.sum(rec[:, field] * normal) / normal.sum(), rel=1e-12)
            mean = row["normal_force_mean_n"]
            assert row["normal_force_min_n"] <= mean <= row["normal_force_max_n"]
            assert row["normal_force_min_n"] + row["normal_force_max_n"] == pytest.approx(2 * mean, rel=1e-12)


def test_twice_the_amplitude_doubles_wear_and_swing_but_not_e(r60_linear, rows):
    """The rows are the linear response times A: wear and the normal force's swing scale
    with it, the ETC does not."""
    lin, inputs = r60_linear.lin, r60_linear.inputs
    double = linear_rows(lin, inputs, _case("excitation.amplitude_m=2.0e-6"), "front_outer", [17, 27], 3e-9)
    single = rows["front_outer"]
    assert (double["amplitude_m"] == 2.0e-6).all()
    for a, b in zip(double["wear_m"], single["wear_m"]):
        assert np.asarray(a) == pytest.approx(2 * np.asarray(b), rel=1e-12, abs=1e-30)
    swing = single["normal_force_max_n"] - single["normal_force_mean_n"]
    double_swing = double["normal_force_max_n"] - double["normal_force_mean_n"]
    assert double_swing.to_numpy() == pytest.approx(2 * swing.to_numpy(), rel=1e-9)
    assert (swing[single["wheel"] == "front_outer"] > 0).all()


def test_the_stored_arrays_are_the_linearisation_and_its_curve(r60_linear, tmp_path):
    """``case_arrays`` for orders 10–11 on the front inner wheel: the arrays of the
    linearisation and one curve (frequency, order = 2πf/Ω, E); through the settled-state file
    (``SettledState.save``/``load``) ``linearisation_from`` gives the same matrices and
    response, ``linear.curves.read_curves`` the same curve, and the curve is E of the direct
    solve at its frequencies (``harmonic_response``; the curve is the modal expansion)."""
    lin, inputs = r60_linear.lin, r60_linear.inputs
    case = _case("excitation.orders=10-11", "excitation.wheels=[front_inner]")
    arrays = case_arrays(lin, case, inputs)
    curve_keys = {f"curve_front_inner_{c}" for c in ("frequency_hz", "order", "evolution_tendency")}
    assert set(arrays) - curve_keys == {f"lin_{name}" for name in
                                        ("q0", "v0", "A_q", "A_v", "C_q", "C_v", "J", "G", "J_rate", "G_rate", "y0",
                                         "patch_wheel", "patch_phase", "rolling_rate")}
    f = arrays["curve_front_inner_frequency_hz"]
    assert np.array_equal(f, curve_frequencies(lin, 1, [10, 11]))
    assert arrays["curve_front_inner_order"] == pytest.approx(2 * np.pi * f / lin.rolling_rate[1], rel=1e-12)
    for i in (0, len(f) // 2, len(f) - 1):
        direct = harmonic_response(lin, 1, float(arrays["curve_front_inner_order"][i]), inputs).tendency(1)
        assert arrays["curve_front_inner_evolution_tendency"][i] == pytest.approx(direct, rel=1e-6, abs=1e-10)

    state = SettledState(case_id="c", q=lin.q0, v=lin.v0, baseline_wear=np.zeros((4, 8)),
                         baseline_stats=np.zeros((4, 2)),
                         patches=np.zeros(1), n_patches=np.zeros(4), residual_rate=0.0, wall_time_s=0.0, linear=arrays)
    state.save(tmp_path / "c.npz")
    loaded = SettledState.load(tmp_path / "c.npz")
    again = linearisation_from(loaded.linear, inputs.model.dof_labels)
    for name in ("q0", "v0", "A_q", "A_v", "C_q", "C_v", "J", "G", "J_rate", "G_rate", "y0", "patch_wheel",
                 "patch_phase", "rolling_rate"):
        assert np.array_equal(getattr(again, name), getattr(lin, name)), name
    assert again.patch_wheel.dtype.kind == "i" and again.dof_labels == lin.dof_labels
    first, second = harmonic_response(lin, 1, 10.0, inputs), harmonic_response(again, 1, 10.0, inputs)
    assert np.array_equal(first.Y, second.Y) and np.array_equal(first.wear, second.wear)
    curves = read_curves(tmp_path / "c.npz", "c")
    assert set(curves["wheel"]) == {"front_inner"}
    assert np.array_equal(curves["evolution_tendency"], arrays["curve_front_inner_evolution_tendency"])
