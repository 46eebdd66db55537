"""``linear.frf`` (the table and figure of ``tramwear frf``) against references outside it.

- A single-degree-of-freedom oscillator, built as a ``Linearisation`` by hand (a body of
  mass m on a suspension k, c, on a contact of stiffness k_c and damping c_n whose radius
  deviation r̂ = e^{iθc} pushes it): every column against the closed-form receptance
  z = (k_c + iωc_n) r̂ / (k + k_c − mω² + iω(c + c_n)), δN = (k_c + iωc_n)(r̂ − z) and the
  wear Ŵ = e^{−iθs0}(α δN − iθ α N0 γ z) (docs/linear.md, "Harmonic response and wear"); at
  the undamped natural frequency the receptance lags the input by 90°.
- A three-coordinate system with three patches on two wheels (one a flange flank that does
  not wear): the first-order system solved by numpy, X = (iωI − S)⁻¹ B with
  S = [[0, I], [A_q, A_v]], B = [0; b], and the outputs C_q X_q + C_v X_v + d, per µm.
- The R = 60 m linearisation (``r60_linear``, tests/conftest.py): E of the table equals
  ``linear.response.tendency_curve`` (the modal expansion, one eigen-decomposition, not the
  table's solve per frequency), with and without the outputs along the motion.
"""

import math

import numpy as np
import pytest

from tramwear_cli.linear.frf import FRF_OUTPUTS, PER_UM, frf_table, patch_names, plot_frf
from tramwear_cli.linear.jacobian import N_OUT, OUT, Linearisation
from tramwear_cli.linear.response import tendency_curve
from tramwear_cli.wheels import WHEELS

RATE = 19.5                      # rolling rate of every rim (rad/s)
M, K, C = 150.0, 5.0e6, 800.0    # body on its suspension
KC, CN = 3.0e8, 2.0e4            # contact stiffness (N/m) and damping (N s/m)
PHASE = 0.03                     # c = x_lead / r of the patch (rad)
N0, ALPHA, GAMMA, S0 = 40.0e3, 2.0e-12, 30.0, -0.004   # load, wear per newton, ds/dz, s at rest


def _lin(A_q, A_v, J, J_rate, C_q, C_v, G, G_rate, y0, patch_wheel, patch_phase, labels):
    return Linearisation(q0=np.zeros(len(labels)), v0=np.zeros(len(labels)), A_q=A_q, A_v=A_v, C_q=C_q, C_v=C_v,
                         J=J, G=G, J_rate=J_rate, G_rate=G_rate, y0=y0, patch_wheel=np.asarray(patch_wheel),
                         patch_phase=np.asarray(patch_phase, dtype=float), rolling_rate=np.full(4, RATE),
                         dof_labels=tuple(labels))


@pytest.fixture
def oscillator():
    return _oscillator(CN)


def _oscillator(cn):
    """The oscillator's linearisation: z (up) of a bridge's modal coordinate, one patch on
    the front outer wheel, N = N0 + k_c (r − z) + c_n (ṙ − ż), D = α N, s = s0 + γ z."""

    def column(**values):
        col = np.zeros((N_OUT, 1))
        for name, value in values.items():
            col[OUT[name], 0] = value
        return col

    y0 = column(normal_force_n=N0, wear_depth_m=ALPHA * N0, wear_angle_rad=S0, rolling_radius_m=0.32,
                wear_position_m=0.32 * S0)[:, 0]
    return _lin(A_q=np.array([[-(K + KC) / M]]), A_v=np.array([[-(C + cn) / M]]),
                J=np.array([[KC / M]]), J_rate=np.array([[cn / M]]),
                C_q=column(normal_force_n=-KC, wear_depth_m=-ALPHA * KC, wear_angle_rad=GAMMA),
                C_v=column(normal_force_n=-cn, wear_depth_m=-ALPHA * cn),
                G=column(normal_force_n=KC, wear_depth_m=ALPHA * KC),
                G_rate=column(normal_force_n=cn, wear_depth_m=ALPHA * cn),
                y0=y0, patch_wheel=[0], patch_phase=[PHASE], labels=["front_bridge.mode1"])


def _closed_form(f, cn=CN):
    omega = 2 * math.pi * f
    theta = omega / RATE
    r_hat = np.exp(1j * theta * PHASE)
    kappa = KC + 1j * omega * cn
    z = kappa * r_hat / (K + KC - M * omega**2 + 1j * omega * (C + cn))
    dN = kappa * (r_hat - z)
    wear = np.exp(-1j * theta * S0) * (ALPHA * dN - 1j * theta * ALPHA * N0 * GAMMA * z)
    return theta, z, dN, wear


def _deg(x):
    return float(np.degrees(np.angle(x)))


FREQUENCIES = [0.5, 37.0, 120.0, 233.3, 400.0]


def test_the_oscillator_table_is_its_closed_form(oscillator):
    """Every column of the oscillator's rows against the closed form (module docstring),
    written from the physics of the system, not from ``linear.response``: order = ω/Ω, E =
    −Re Ŵ, |Ŵ|, arg Ŵ, and per µm the modal coordinate z, δN, δD = α δN, δs = γ z."""
    table = frf_table(oscillator, 0, FREQUENCIES)
    assert list(table["frequency_hz"]) == FREQUENCIES
    for (_, row), f in zip(table.iterrows(), FREQUENCIES):
        theta, z, dN, wear = _closed_form(f)
        assert row["order"] == pytest.approx(theta, rel=1e-12)
        assert row["evolution_tendency"] == pytest.approx(-wear.real, rel=1e-9)
        assert row["wear_amplitude_ratio"] == pytest.approx(abs(wear), rel=1e-9)
        assert row["wear_phase_deg"] == pytest.approx(_deg(wear) % 360.0, abs=1e-7)
        assert row["front_bridge.mode1_amp"] == pytest.approx(PER_UM * abs(z), rel=1e-9)
        assert row["front_bridge.mode1_phase_deg"] == pytest.approx(_deg(z), abs=1e-7)
        assert row["front_outer.patch0.normal_force_n_amp"] == pytest.approx(PER_UM * abs(dN), rel=1e-9)
        assert row["front_outer.patch0.normal_force_n_phase_deg"] == pytest.approx(_deg(dN), abs=1e-7)
        assert row["front_outer.patch0.wear_depth_m_amp"] == pytest.approx(PER_UM * ALPHA * abs(dN), rel=1e-9)
        assert row["front_outer.patch0.wear_angle_rad_amp"] == pytest.approx(PER_UM * GAMMA * abs(z), rel=1e-9)
        assert row["front_outer.patch0.creepage_x_amp"] == 0.0


def test_at_the_natural_frequency_the_receptance_lags_by_a_quarter_period():
    """Without contact damping the input is k_c r̂; at ω_n = √((k + k_c)/m) the receptance is
    k_c r̂ / (iω_n c): amplitude k_c / (ω_n c), phase θ_n c − 90°, its largest over frequency
    (light damping, ζ = 0.002)."""
    lin = _oscillator(0.0)
    omega_n = math.sqrt((K + KC) / M)
    f_n = omega_n / (2 * math.pi)
    row = frf_table(lin, 0, [f_n]).iloc[0]
    assert row["front_bridge.mode1_amp"] == pytest.approx(PER_UM * KC / (omega_n * C), rel=1e-9)
    assert row["front_bridge.mode1_phase_deg"] == pytest.approx(math.degrees(omega_n / RATE * PHASE) - 90.0, abs=1e-7)
    around = frf_table(lin, 0, f_n * np.array([0.98, 0.995, 1.005, 1.02]))
    assert (around["front_bridge.mode1_amp"] < row["front_bridge.mode1_amp"]).all()


def test_zero_frequency_is_the_static_deflection(oscillator):
    """At f → 0 the deviation lifts the body by k_c/(k + k_c) of itself, in phase, and the
    patch keeps k k_c/(k + k_c) per metre (two springs in series)."""
    row = frf_table(oscillator, 0, [1e-9]).iloc[0]
    assert row["front_bridge.mode1_amp"] == pytest.approx(PER_UM * KC / (K + KC), rel=1e-9)
    assert row["front_bridge.mode1_phase_deg"] == pytest.approx(0.0, abs=1e-6)
    assert row["front_outer.patch0.normal_force_n_amp"] == pytest.approx(PER_UM * K * KC / (K + KC), rel=1e-9)


@pytest.fixture
def three():
    """Three coordinates (a car body and two bridge modes), patches: front outer 0, front
    inner 0 (tread) and 1 (flange flank: no wear, depth 0 at rest)."""
    rng = np.random.default_rng(7)
    n, P = 3, 3
    root = rng.normal(size=(n, n))
    stiffness = root @ root.T * 1e5 + np.eye(n) * 1e6
    damping = np.eye(n) * 300.0 + 0.05 * stiffness * 1e-3
    mass = np.diag([900.0, 120.0, 80.0])
    y0 = np.abs(rng.normal(size=N_OUT * P)) + 0.1
    y0[2 * N_OUT + OUT["wear_depth_m"]] = 0.0
    m = N_OUT * P
    return _lin(A_q=-np.linalg.solve(mass, stiffness), A_v=-np.linalg.solve(mass, damping),
                J=rng.normal(size=(n, P)) * 1e5, J_rate=rng.normal(size=(n, P)) * 1e2,
                C_q=rng.normal(size=(m, n)), C_v=rng.normal(size=(m, n)) * 1e-2,
                G=rng.normal(size=(m, P)), G_rate=rng.normal(size=(m, P)) * 1e-2, y0=y0,
                patch_wheel=[0, 1, 1], patch_phase=[0.01, -0.02, 0.07],
                labels=["carbody.z", "front_bridge.mode1", "front_bridge.mode2"])


def test_the_table_is_the_first_order_system_solved_by_hand(three):
    """Wheel 1 excited: b = Σ_k (J_k + iωJ'_k) e^{iθc_k} over its patches, X = (iωI − S)⁻¹[0; b],
    Y = C_q X_q + C_v X_v + Σ_k (G_k + iωG'_k) e^{iθc_k}, Ŵ = Σ over the worn patches of
    e^{−iθs_k}(δD_k − iθ D_k δs_k) (the flank patch left out)."""
    lin = three
    n = 3
    S = np.block([[np.zeros((n, n)), np.eye(n)], [lin.A_q, lin.A_v]])
    freqs = [3.0, 17.5, 64.0]
    table = frf_table(lin, 1, freqs)
    names = ["front_outer.patch0", "front_inner.patch0", "front_inner.patch1"]
    for (_, row), f in zip(table.iterrows(), freqs):
        omega = 2 * math.pi * f
        theta = omega / RATE
        rate = 1j * omega
        r_hat = np.exp(1j * theta * lin.patch_phase[[1, 2]])
        b = (lin.J[:, [1, 2]] + rate * lin.J_rate[:, [1, 2]]) @ r_hat
        d = (lin.G[:, [1, 2]] + rate * lin.G_rate[:, [1, 2]]) @ r_hat
        X = np.linalg.solve(1j * omega * np.eye(2 * n) - S, np.concatenate([np.zeros(n), b]))
        Y = lin.C_q @ X[:n] + lin.C_v @ X[n:] + d
        p = 1   # the worn patch of the front inner wheel
        depth, angle = Y[p * N_OUT + OUT["wear_depth_m"]], Y[p * N_OUT + OUT["wear_angle_rad"]]
        wear = np.exp(-1j * theta * lin.y0[p * N_OUT + OUT["wear_angle_rad"]]) * (
            depth - 1j * theta * lin.y0[p * N_OUT + OUT["wear_depth_m"]] * angle)
        assert row["order"] == pytest.approx(theta, rel=1e-12)
        assert row["evolution_tendency"] == pytest.approx(-wear.real, rel=1e-9)
        assert row["wear_amplitude_ratio"] == pytest.approx(abs(wear), rel=1e-9)
        for i, label in ((1, "front_bridge.mode1"), (2, "front_bridge.mode2")):
            assert row[f"{label}_amp"] == pytest.approx(PER_UM * abs(X[i]), rel=1e-9)
            assert row[f"{label}_phase_deg"] == pytest.approx(_deg(X[i]), abs=1e-6)
        for p, name in enumerate(names):
            for out in FRF_OUTPUTS:
                value = PER_UM * Y[p * N_OUT + OUT[out]]
                assert row[f"{name}.{out}_amp"] == pytest.approx(abs(value), rel=1e-9)
                assert row[f"{name}.{out}_phase_deg"] == pytest.approx(_deg(value), abs=1e-6)


def test_the_columns_are_the_documented_ones(three):
    """Per frequency: frequency, order, E, |Ŵ/Â| and its phase; amplitude and phase of the
    six outputs of every patch, named <wheel>.patch<k> in the wheel's order; of the bridges'
    modal coordinates only (not the car body)."""
    table = frf_table(three, 1, [10.0, 20.0])
    assert patch_names(three) == [f"{WHEELS[0]}.patch0", f"{WHEELS[1]}.patch0", f"{WHEELS[1]}.patch1"]
    expected = {"frequency_hz", "order", "evolution_tendency", "wear_amplitude_ratio", "wear_phase_deg"}
    expected |= {f"{p}.{out}_{part}" for p in patch_names(three) for out in FRF_OUTPUTS
                 for part in ("amp", "phase_deg")}
    expected |= {f"front_bridge.mode{i}_{part}" for i in (1, 2) for part in ("amp", "phase_deg")}
    assert set(table.columns) == expected and len(table) == 2
    assert FRF_OUTPUTS == ("normal_force_n", "creepage_x", "creepage_y", "spin_1pm", "wear_depth_m", "wear_angle_rad")
    assert ((table["wear_phase_deg"] >= 0) & (table["wear_phase_deg"] < 360)).all()
    # E = −Re Ŵ = −|Ŵ| cos(arg Ŵ): the three wear columns describe one complex number
    e = -table["wear_amplitude_ratio"] * np.cos(np.radians(table["wear_phase_deg"]))
    assert table["evolution_tendency"].to_numpy() == pytest.approx(e.to_numpy(), rel=1e-9)
    phases = table[[c for c in table.columns if c.endswith("_phase_deg") and c != "wear_phase_deg"]]
    assert ((phases >= -180) & (phases <= 180)).all().all()


def test_the_figure_draws_the_table(three):
    """The figure against the table it draws: E over f, one |δN| line per patch of the plotted
    wheel (not the other wheel's), one line per bridge mode."""
    table = frf_table(three, 1, np.linspace(5.0, 60.0, 12))
    fig = plot_frf(table, "front_inner")
    ax = fig.axes
    assert len(ax) == 4
    assert np.array_equal(ax[0].lines[0].get_ydata(), table["evolution_tendency"])
    assert np.array_equal(ax[0].lines[0].get_xdata(), table["frequency_hz"])
    assert [line.get_label() for line in ax[1].lines] == ["front_inner.patch0 N", "front_inner.patch1 N"]
    assert np.array_equal(ax[1].lines[1].get_ydata(), table["front_inner.patch1.normal_force_n_amp"])
    assert sorted(line.get_label() for line in ax[3].lines) == ["front_bridge.mode1", "front_bridge.mode2"]


@pytest.mark.parametrize("wheel", [0, 1])
def test_e_of_the_r60_table_is_the_modal_expansion(r60_linear, wheel):
    """At R = 60 m: the table's E (a solve per frequency, ``harmonic_response``) equals
    ``tendency_curve``'s (the modal expansion of the first-order system), with the Jacobians'
    outputs and with the outputs along the motion (the kernel inputs); patch and bridge mode
    columns for all six patches and the four bridge modes."""
    lin, inputs = r60_linear.lin, r60_linear.inputs
    f = np.array([6.0, 53.4, 97.1, 140.0])
    plain = frf_table(lin, wheel, f)
    assert plain["evolution_tendency"].to_numpy() == pytest.approx(tendency_curve(lin, wheel, f), rel=1e-8, abs=1e-12)
    along = frf_table(lin, wheel, f, inputs)
    assert along["evolution_tendency"].to_numpy() == pytest.approx(tendency_curve(lin, wheel, f, inputs),
                                                                   rel=1e-6, abs=1e-10)
    assert along["order"].to_numpy() == pytest.approx(2 * np.pi * f / lin.rolling_rate[wheel], rel=1e-12)
    assert sum(c.endswith(".normal_force_n_amp") for c in along.columns) == 6
    assert sorted(c[:-4] for c in along.columns if ".mode" in c and c.endswith("_amp")) == [
        "front_bridge.mode1", "front_bridge.mode2", "rear_bridge.mode1", "rear_bridge.mode2"]
