"""The closed loop on a synthetic linear wear response: each step multiplies c_θ by
(1 + n E_θ) exactly, the mean wear does not count, the rows round-trip for resuming."""

import math

import numpy as np
import pytest

from tramwear_cli.etc.tendency import bin_average_attenuation
from tramwear_cli.evolve.loop import (
    EvolutionFailure, StepWear, coefficients_at, evolve, harmonic_arrays, initial_coefficients, rows_of,
)
from tramwear_cli.excitation.oor import OorSpectrum

N_BINS = 180
ORDERS = [5, 17, 26, 44]
E = {5: -2e-3, 17: 5e-3, 26: -1e-2, 44: 8e-3}
RADIUS = np.array([0.318, 0.322, 0.319, 0.321])
BETA = 2 * np.pi * (np.arange(N_BINS) + 0.5) / N_BINS


def linear_response(amp, order, phase):
    """Wear Ŵ_θ = −E_θ c_θ on every wheel (plus a uniform 3 nm), stored as bin averages."""
    wear = np.full((4, N_BINS), 3e-9)
    for w in range(4):
        for a, o, p in zip(amp[w], order[w], phase[w]):
            coeff = -E[int(o)] * a * np.exp(1j * p)
            wear[w] += bin_average_attenuation(int(o), N_BINS) * np.real(coeff * np.exp(1j * o * BETA))
    return StepWear(wear, RADIUS)


def test_each_step_multiplies_by_one_plus_n_e():
    spectra = {"front_inner": OorSpectrum(np.array(ORDERS), np.full(4, 1e-6), np.radians([0, 30, 60, 90]))}
    c0 = initial_coefficients(spectra, ORDERS)
    assert np.all(c0[[0, 2, 3]] == 0)
    rows = evolve(c0, ORDERS, distance_km=0.05, steps=5, simulate=linear_response)
    n = 0.01e3 / (2 * math.pi * RADIUS[1])
    last = rows[(rows["step"] == 5) & (rows["wheel"] == "front_inner")].set_index("order")
    for j, o in enumerate(ORDERS):
        assert last.loc[o, "amplitude_m"] == pytest.approx(1e-6 * (1 + n * E[o]) ** 5, rel=1e-10)
        assert last.loc[o, "phase_deg"] == pytest.approx([0, 30, 60, 90][j], abs=1e-9)
    assert rows[rows["wheel"] == "front_outer"]["amplitude_m"].max() == 0.0
    assert sorted(rows["distance_km"].unique()) == pytest.approx([0.01, 0.02, 0.03, 0.04, 0.05])


def test_resume_from_the_stored_rows_gives_the_same_result():
    spectra = {"front_inner": OorSpectrum(np.array(ORDERS), np.full(4, 1e-6), np.radians([10, 20, 30, 40]))}
    c0 = initial_coefficients(spectra, ORDERS)
    full = evolve(c0, ORDERS, distance_km=0.04, steps=4, simulate=linear_response)
    first = full[full["step"] <= 2]  # what an interrupted run had written
    rest = evolve(coefficients_at(first, 2, ORDERS), ORDERS, distance_km=0.04, steps=4, simulate=linear_response,
                  start_step=2)
    a = full[full["step"] > 2].reset_index(drop=True)
    assert np.allclose(a["amplitude_m"], rest["amplitude_m"], rtol=1e-12)
    assert np.allclose(a["phase_deg"], rest["phase_deg"], atol=1e-9)


def test_kernel_arrays_and_rows():
    c = np.zeros((4, 2), dtype=complex)
    c[1] = [1e-6, 2e-6j]
    amp, order, phase = harmonic_arrays(c, [3, 7])
    assert amp.shape == order.shape == phase.shape == (4, 2)
    assert order[0].tolist() == [3.0, 7.0] and phase[1].tolist() == pytest.approx([0.0, math.pi / 2])
    rows = rows_of(0, 0.0, c, [3, 7])
    assert len(rows) == 8 and rows.loc[3, "amplitude_m"] == pytest.approx(2e-6)


def test_a_failed_step_names_the_step():
    def failing(amp, order, phase):
        return StepWear(np.zeros((4, N_BINS)), RADIUS, ok=False, reason="loss of contact")
    with pytest.raises(EvolutionFailure, match=r"step 1 \(0 km -> 0.01 km\): loss of contact"):
        evolve(np.zeros((4, 1), dtype=complex), [5], distance_km=0.02, steps=2, simulate=failing)


class FakeSettled:
    def save(self, path):
        path.write_text("settled")


def test_folder_resumes_after_an_interruption_and_refuses_other_inputs(tmp_path):
    from tramwear_cli.evolve.run import EvolveFolder, EvolveInputs, run_evolution
    from tramwear_cli.excitation import write_spectrum_file
    from tramwear_cli.scenario import scenario_from_dict
    from tramwear_cli.study.store import StoreError

    spectrum = OorSpectrum(np.array(ORDERS), np.full(4, 1e-6), np.zeros(4))
    write_spectrum_file(tmp_path / "w.txt", spectrum)
    case = scenario_from_dict({"name": "e"}, source="e.yaml").cases()[0]
    inputs = EvolveInputs(case, {"front_inner": spectrum}, {"front_inner": tmp_path / "w.txt"}, ORDERS, 0.04, 4)
    folder = EvolveFolder(tmp_path / "out")
    calls = []

    def simulator(case, settled):
        def simulate(amp, order, phase):
            calls.append(1)
            if len(calls) == 3:
                raise KeyboardInterrupt
            return linear_response(amp, order, phase)
        return simulate

    kwargs = dict(settle=lambda case: FakeSettled(), load_settled=lambda path: FakeSettled(),
                  make_simulate=simulator, report=lambda text: None)
    with pytest.raises(KeyboardInterrupt):
        run_evolution(inputs, folder, **kwargs)
    assert sorted(folder.read_table()["step"].unique()) == [0, 1, 2]
    table = run_evolution(inputs, folder, **kwargs)
    assert len(calls) == 5 and sorted(table["step"].unique()) == [0, 1, 2, 3, 4]
    n = 0.01e3 / (2 * math.pi * RADIUS[1])
    last = table[(table["step"] == 4) & (table["wheel"] == "front_inner")].set_index("order")
    assert last.loc[17, "amplitude_m"] == pytest.approx(1e-6 * (1 + n * E[17]) ** 4, rel=1e-10)
    assert last.loc[17, "revolutions"] == pytest.approx(n, rel=1e-12)
    other = EvolveInputs(case, inputs.spectra, inputs.files, [5, 17], 0.04, 4)
    with pytest.raises(StoreError, match="holds an evolution of other inputs"):
        run_evolution(other, folder, **kwargs)
    assert len(run_evolution(other, folder, fresh=True, **kwargs)) == 5 * 4 * 2
