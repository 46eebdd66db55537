"""Solid-axle combination of the wear transfer (tramwear_cli.etc.coupled) against synthetic
transfer data with known answers: the transfer is recovered from circumferential arrays,
the coupled E follows superposition (docs/design.md §2), the worst case over ψ equals a brute-force
search, and the growth modes are the eigenpairs that repeated revolutions select."""

import math

import numpy as np
import pandas as pd
import pytest

from tramwear_cli.etc.coupled import (
    COUPLED_COLUMNS,
    coupled_etc_table,
    growth_modes,
    tendency_with_phase,
    transfer_matrix,
    worst_case_tendency,
)

N_BINS = 360
A0 = 1e-6
WHEELS = ("front_outer", "front_inner", "rear_outer", "rear_inner")


def _wear(c: complex, order: int, n: int = N_BINS, bin_average: bool = True) -> np.ndarray:
    """Circumferential wear whose order-θ coefficient (1/π)∫W e^{-iθβ}dβ is ``c``:
    W = |c| cos(θβ + arg c) (+ a mean and an order-(θ+1) part that must not matter), as bin
    averages over [2πk/N, 2π(k+1)/N) like the simulation's accumulation."""
    beta = 2 * np.pi * (np.arange(n) + 0.5) / n
    x = np.pi * order / n
    att = np.sin(x) / x if bin_average else 1.0
    return att * np.real(c * np.exp(1j * order * beta)) + 3e-9 + 0.2 * abs(c) * np.cos((order + 1) * beta)


def _rows(H_by_order: dict[int, np.ndarray], pair=("front_outer", "front_inner"), case_id="c1",
          failed: set = frozenset()) -> pd.DataFrame:
    """Unit rows with the given transfer: OOR A0 cos(θβ) on each excited wheel of ``pair``."""
    beta = 2 * np.pi * (np.arange(N_BINS) + 0.5) / N_BINS
    rows = []
    for order, H in H_by_order.items():
        for j, excited in enumerate(pair):
            for w in WHEELS:
                i = pair.index(w) if w in pair else None
                c = H[i, j] * A0 if i is not None else 1e-3 * A0
                rows.append(dict(
                    case_id=case_id, excited_wheel=excited, order=order, wheel=w,
                    status="failed" if (order, excited) in failed else "ok", reason="",
                    speed_mps=6.25, rolling_radius_m=0.32 if w.endswith("outer") else 0.318,
                    wear_m=_wear(c, order).tolist(),
                    initial_m=(A0 * np.cos(order * beta) if w == excited else np.zeros(N_BINS)).tolist(),
                ))
    return pd.DataFrame(rows)


H1 = np.array([[-2.0e-3 + 1.0e-3j, 0.8e-3 - 0.5e-3j],
               [1.5e-3 + 0.2e-3j, 1.0e-3 - 2.0e-3j]])


def test_transfer_matrix_recovers_the_synthetic_transfer():
    rows = _rows({7: H1, 30: 2 * H1})
    np.testing.assert_allclose(transfer_matrix(rows, 7, ("front_outer", "front_inner")), H1, rtol=1e-9, atol=1e-15)
    np.testing.assert_allclose(transfer_matrix(rows, 30, ("front_outer", "front_inner")), 2 * H1, rtol=1e-9)


def test_transfer_matrix_names_a_missing_excitation_and_a_failed_run():
    rows = _rows({5: H1})
    only_outer = rows[rows["excited_wheel"] == "front_outer"]
    with pytest.raises(ValueError, match="no run with OOR on front_inner"):
        transfer_matrix(only_outer, 5, ("front_outer", "front_inner"))
    with pytest.raises(ValueError, match="the run with OOR on front_inner failed"):
        transfer_matrix(_rows({5: H1}, failed={(5, "front_inner")}), 5, ("front_outer", "front_inner"))


def test_in_phase_tendency_is_the_superposed_wear():
    # Same polygon on both wheels, in phase: wear on wheel i = (H_i0 + H_i1) Â, so E_i = -Re(H_i0 + H_i1).
    np.testing.assert_allclose(tendency_with_phase(H1, 0.0), [-(H1[0, 0] + H1[0, 1]).real, -(H1[1, 0] + H1[1, 1]).real])
    # Anti-phase: Â_1 = -Â_0.
    np.testing.assert_allclose(tendency_with_phase(H1, math.pi), [-(H1[0, 0] - H1[0, 1]).real, -(H1[1, 1] - H1[1, 0]).real],
                               atol=1e-18)
    # Unequal amplitudes: Â_1 = 2 i Â_0 (ψ = 90°).
    e = tendency_with_phase(H1, math.pi / 2, 2.0)
    assert e[0] == pytest.approx(-(H1[0, 0] + 2j * H1[0, 1]).real)
    assert e[1] == pytest.approx(-(H1[1, 0] / 2j + H1[1, 1]).real)


def test_without_transfer_between_the_wheels_everything_is_the_own_etc():
    H = np.diag([1.5e-3 - 1e-3j, -0.7e-3 + 2e-3j])
    own = -np.real(np.diag(H))
    for psi in (0.0, 1.0, math.pi):
        np.testing.assert_allclose(tendency_with_phase(H, psi), own)
    np.testing.assert_allclose(worst_case_tendency(H)[0], own)
    modes = growth_modes(H)
    assert [m.evolution_tendency for m in modes] == pytest.approx(sorted(own, reverse=True))
    np.testing.assert_allclose(modes[0].amplitudes, [0.0, 1.0], atol=1e-15)  # wheel 1 alone grows fastest


def test_worst_case_matches_a_brute_force_search_over_the_phase():
    psi = np.linspace(0.0, 2 * np.pi, 7201)
    e = np.array([tendency_with_phase(H1, p) for p in psi])
    worst, worst_psi = worst_case_tendency(H1)
    np.testing.assert_allclose(worst, e.max(axis=0), rtol=1e-6)
    for i in range(2):
        d = (np.degrees(psi[np.argmax(e[:, i])]) - worst_psi[i] + 180) % 360 - 180
        assert d == pytest.approx(0.0, abs=0.1)


def test_growth_modes_of_a_symmetric_pair_are_in_and_anti_phase():
    # H = [[h, g], [g, h]]: eigenvalues h ± g with vectors (1, 1) and (1, -1).
    h, g = -1.0e-3 + 0.5e-3j, -0.6e-3 + 0.1e-3j
    modes = growth_modes(np.array([[h, g], [g, h]]))
    assert modes[0].evolution_tendency == pytest.approx(-(h + g).real)  # in phase grows fastest
    assert modes[1].evolution_tendency == pytest.approx(-(h - g).real)
    np.testing.assert_allclose(modes[0].amplitudes, [1.0, 1.0])
    assert modes[0].phases_deg[1] == pytest.approx(0.0, abs=1e-9)
    assert modes[1].phases_deg[1] == pytest.approx(180.0)


def test_the_fastest_mode_is_what_repeated_revolutions_select():
    # a_{n+1} = a_n - H a_n (next OOR = initial minus wear, docs/design.md §2): after many
    # revolutions the pattern is the fastest-growing eigenvector and grows at 1 + E per revolution.
    H = 50 * H1  # larger, so that the iteration separates the modes quickly
    mode = growth_modes(H)[0]
    a = np.array([1.0, 0.3 + 0.2j])
    for _ in range(3000):
        a = a - H @ a
        a /= abs(a[0])
    ratio = a[1] / a[0]
    assert abs(ratio) == pytest.approx(mode.amplitudes[1] / mode.amplitudes[0], rel=1e-6)
    assert np.degrees(np.angle(ratio)) == pytest.approx(mode.phases_deg[1], abs=1e-4)
    grow = abs((a - H @ a)[0] / a[0])
    assert grow == pytest.approx(abs(1 - mode.eigenvalue), rel=1e-9)
    assert grow - 1 == pytest.approx(mode.evolution_tendency, rel=0.1)  # first order in |λ|
    # The mode's E is the same on both wheels when the OOR has the mode's shape.
    rho, psi = mode.amplitudes[1] / mode.amplitudes[0], math.radians(mode.phases_deg[1])
    np.testing.assert_allclose(tendency_with_phase(H, psi, rho), [mode.evolution_tendency] * 2, rtol=1e-9)


def test_coupled_table_from_unit_rows():
    rear = np.array([[1e-3, 0.0], [0.0, -1e-3]], dtype=complex)
    rows = pd.concat([_rows({4: H1, 9: 0.5 * H1}), _rows({4: rear}, pair=("rear_outer", "rear_inner")),
                      _rows({4: H1}, case_id="c2", failed={(4, "front_outer")})], ignore_index=True)
    table = coupled_etc_table(rows)
    assert list(table.columns) == COUPLED_COLUMNS
    c1 = table[table["case_id"] == "c1"]
    assert sorted(set(zip(c1["wheelset"], c1["order"]))) == [("front", 4), ("front", 9), ("rear", 4)]
    r = c1[(c1["wheel"] == "front_inner") & (c1["order"] == 4)].iloc[0]
    assert r["coupled_wheel"] == "front_outer" and r["status"] == "ok"
    assert r["own_tendency"] == pytest.approx(-H1[1, 1].real, rel=1e-9)
    assert r["in_phase_tendency"] == pytest.approx(-(H1[1, 0] + H1[1, 1]).real, rel=1e-9)
    assert r["cross_ratio"] == pytest.approx(abs(H1[1, 0]) / abs(H1[1, 1]), rel=1e-9)
    assert r["frequency_hz"] == pytest.approx(6.25 * 4 / (2 * math.pi * 0.318))
    assert r["mode_tendency"] == pytest.approx(growth_modes(H1)[0].evolution_tendency, rel=1e-9)
    rear_rows = c1[c1["wheelset"] == "rear"]
    assert rear_rows["mode_tendency"].iloc[0] == pytest.approx(1e-3, rel=1e-9)  # rear_inner alone grows
    failed = table[table["case_id"] == "c2"]
    assert (failed["status"] == "failed").all() and failed["reason"].str.contains("failed").all()


@pytest.mark.slow
def test_superposition_against_a_simultaneous_run_of_the_real_simulation():
    """The combination rests on superposition (docs/design.md §2: linear in the small OOR). Check it
    on the real simulation of a solid axle (R = 60 m, case D, short solver settings, ~40 s):
    OOR A0 cos(θβ) on both front wheels at once gives the E that the transfer measured with
    one excited wheel at a time predicts for ψ = 0 (measured: within 0.036 % of max |E|, 0.04 %
    at the rest start; the direct run must start and wait as the units do: at the rest start with
    ``solver.transient_s`` instead of the units' transient it was off by 3.4 %)."""
    from tramwear_cli.etc import fourier_coefficient, harmonic_deviation
    from tramwear_cli.scenario import scenario_from_dict
    from tramwear_cli.units.recipes import recording_run, transient_for
    from tramwear_cli.units.work import run_unit, settle_case

    raw = {"name": "superposition", "base": {
        "track": {"curve_radius_m": 60}, "vehicle": {"flexibility": "D", "wheelset": "solid"},
        "excitation": {"orders": [12, 24], "wheels": ["front_outer", "front_inner"]},
        "solver": {"settle_s": 0.5, "transient_s": 0.1, "revolutions": 1}}}
    case = scenario_from_dict(raw).cases()[0].to_dict()
    settled = settle_case(case)
    rows = pd.concat([run_unit(case, settled, w, [12, 24]) for w in ("front_outer", "front_inner")])
    rows["case_id"] = case["case_id"]
    inputs = settled.inputs(case)   # at the step the units ran with (solver.time_step_s: auto)
    for order in (12, 24):
        H = transfer_matrix(rows, order, ("front_outer", "front_inner"))
        # the units' transient (longer near lightly damped modes; one spin rate on a solid axle)
        # and the units' start (solver.unit_start: on the linear response to both wheels' OOR)
        both = recording_run(inputs, settled, np.array([A0, A0, 0.0, 0.0]), np.array([order, order, 0.0, 0.0]),
                             transient_for(inputs, settled, 0, float(order)))
        assert both.ok, both.reason
        wear = both.wear_per_revolution() - settled.baseline_wear
        a_hat = fourier_coefficient(harmonic_deviation(order, inputs.n_bins, A0), order)
        direct = [-(fourier_coefficient(wear[i], order, bin_average=True) / a_hat).real for i in range(2)]
        predicted = tendency_with_phase(H, 0.0)
        scale = np.max(np.abs(predicted))
        np.testing.assert_allclose(direct, predicted, atol=0.005 * scale)
        # and the coupling matters here: the own term alone is measurably different
        assert abs(-H[0, 0].real - direct[0]) > 1e-3 * scale
