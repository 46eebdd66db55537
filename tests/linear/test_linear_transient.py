"""The wait before recording (linear.transient): the ramp plus DECAYS decay times of a lightly
damped mode near the excitation, the default elsewhere, capped.

The figures are those of the module's own example: the front bridge's 2nd bending mode in
the R = 60 m curve, 51.9 Hz with σ = −6.5 1/s (half-power width σ/π = 2.07 Hz)."""

from __future__ import annotations

import numpy as np
import pytest

from tramwear_cli.linear.transient import DECAYS, MAX_TRANSIENT_S, NEAR_BANDWIDTHS, transient_s

MODE_HZ, SIGMA = 51.9, -6.5
DEFAULT, RAMP = 0.2, 0.1


def test_a_lightly_damped_mode_at_the_excitation_sets_the_wait():
    got = transient_s(MODE_HZ, np.array([MODE_HZ]), np.array([SIGMA]), DEFAULT, RAMP)
    assert got == pytest.approx(RAMP + DECAYS / 6.5)   # 0.715 s: e^-4 of its free vibration left


def test_the_band_ends_at_near_bandwidths_half_power_widths():
    width = -SIGMA / np.pi
    inside = MODE_HZ + 0.999 * NEAR_BANDWIDTHS * width
    outside = MODE_HZ + 1.001 * NEAR_BANDWIDTHS * width
    assert transient_s(inside, np.array([MODE_HZ]), np.array([SIGMA]), DEFAULT, RAMP) > DEFAULT
    assert transient_s(outside, np.array([MODE_HZ]), np.array([SIGMA]), DEFAULT, RAMP) == DEFAULT


def test_unstable_or_undamped_modes_and_well_damped_ones_leave_the_default():
    # sigma >= 0 has no decay time; a mode whose decay is shorter than the default changes nothing
    assert transient_s(MODE_HZ, np.array([MODE_HZ, MODE_HZ]), np.array([0.0, 0.3]), DEFAULT, RAMP) == DEFAULT
    assert transient_s(MODE_HZ, np.array([MODE_HZ]), np.array([-200.0]), DEFAULT, RAMP) == DEFAULT


def test_the_wait_is_capped_but_never_below_the_default():
    nearly_undamped = np.array([-1e-3])
    assert transient_s(MODE_HZ, np.array([MODE_HZ]), nearly_undamped, DEFAULT, RAMP) == MAX_TRANSIENT_S
    assert transient_s(MODE_HZ, np.array([MODE_HZ]), nearly_undamped, 3.0, RAMP) == 3.0
