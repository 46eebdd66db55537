"""The wear laid on the circumference when it is evaluated once per block of steps.

``kernel.record_step`` is driven with a synthetic rolling wheel whose single patch has the
depth per passage d(β) = d0 + d1 cos(θβ + φ) at its evaluation. The analytic result of the
block rule (each evaluation laid over the material swept during its block, centred on the
evaluation): the bins hold the sample-and-hold of d over blocks of angular length L = kΔβ,
so over R revolutions the mean is R d0 exactly (the blocks tile the recording) and the
order-θ coefficient is R d1 e^{iφ} sinc(θL/2), in phase: no lag from sampling.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from tramwear_cli.etc.tendency import fourier_coefficient
from tramwear_cli.scenario import load_scenario
from tramwear_cli.scenario.errors import ScenarioError
from tramwear_cli.simulation import layout as L
from tramwear_cli.simulation.bundles import new_recorder, new_workspace
from tramwear_cli.simulation.kernel import record_step
from tramwear_cli.simulation.setup import wear_every_steps

N_BINS = 720
STEPS_PER_REV = 3600


def _record(block_len: int, order: int, phase: float, revolutions: int = 2, d0=2e-9, d1=1e-9,
            x_wear=0.0, radius=0.33) -> np.ndarray:
    ws = new_workspace(1, 1, 2, 2)
    rec = new_recorder(N_BINS)
    dbeta = 2 * math.pi / STEPS_PER_REV
    target = 2 * math.pi * revolutions
    evaluate_at = (block_len + 1) // 2 - 1
    beta = 0.3   # any start
    i = 0
    while rec.record_state[0, 2] == 0.0:
        ws.beta_prev[:] = beta
        beta += dbeta
        ws.beta[:] = beta
        pos = i % block_len
        evaluated = pos == evaluate_at
        ws.n_patches[:] = 1
        depth = d0 + d1 * math.cos(order * (beta + x_wear / radius) + phase) if evaluated else 0.0
        ws.patches[:, 0, L.K_WEAR_DEPTH] = depth
        ws.patches[:, 0, L.K_X_WEAR] = x_wear
        ws.patches[:, 0, L.K_RADIUS] = radius
        ws.patches[:, 0, L.K_NORMAL] = 1.0
        record_step(ws, rec, target, pos, block_len, evaluated)
        i += 1
    return rec.wear_bins[0].copy()


@pytest.mark.parametrize("order", [27, 45])
@pytest.mark.parametrize("block_len", [1, 2, 3, 4])
def test_block_wear_is_the_centred_sample_and_hold_of_the_depth(block_len, order):
    """Blocks of 0.1-0.4 degrees, shorter than a bin (0.5 degrees), as the default 1 mm is
    (0.17 degrees): the bins' order-theta coefficient is the hold's, sinc(theta L / 2) of the
    depth's, within 3e-4 (the bin-average correction's own error for a held, not smooth,
    function; blocks as long as a bin or two alias by up to 0.6 % where their edges fall on
    the bins' edges)."""
    phase, revolutions = 0.7, 2
    bins = _record(block_len, order, phase, revolutions)
    length = block_len * 2 * math.pi / STEPS_PER_REV
    x = 0.5 * order * length
    expected = revolutions * 1e-9 * np.exp(1j * phase) * (math.sin(x) / x)
    got = fourier_coefficient(bins, order, bin_average=True)
    assert abs(got - expected) < 3e-4 * abs(expected)
    assert np.mean(bins) == pytest.approx(revolutions * 2e-9, rel=1e-9)


def test_block_wear_follows_the_patch_offset_on_the_material():
    """A wear position x_wear ahead of the wheel centre lays the wear at β + x_wear / r."""
    bins = _record(4, 12, 0.0, x_wear=0.004)
    length = 4 * 2 * math.pi / STEPS_PER_REV
    x = 0.5 * 12 * length
    expected = 2 * 1e-9 * (math.sin(x) / x)
    assert abs(fourier_coefficient(bins, 12, bin_average=True) - expected) < 1e-4 * expected


def test_wear_every_steps_rolls_at_most_the_sample_length():
    assert wear_every_steps(1.0, 6.25, 4e-5) == 4      # 0.25 mm per step
    assert wear_every_steps(1.0, 11.1, 4e-5) == 2      # 0.44 mm per step
    assert wear_every_steps(0.0, 6.25, 4e-5) == 1      # every step
    assert wear_every_steps(0.1, 6.25, 4e-5) == 1


def test_a_force_grid_finer_than_the_wear_grid_is_refused(tmp_path):
    path = tmp_path / "s.yaml"
    path.write_text("name: s\nbase:\n  solver:\n    fastsim_grid: [24, 12]\n    force_grid: [32, 12]\n")
    with pytest.raises(ScenarioError, match="force_grid .* is finer than fastsim_grid"):
        load_scenario(path)


def test_a_block_cut_short_before_its_evaluation_wears_its_own_material():
    """23 steps a block: 7200 steps end one step into a block, before its evaluation. A
    constant depth must still wear every material point alike (no point twice, none skipped)."""
    bins = _record(23, 12, 0.0, d1=0.0)
    assert np.ptp(bins) < 1e-9 * np.mean(bins)
    assert np.mean(bins) == pytest.approx(2 * 2e-9, rel=1e-9)
