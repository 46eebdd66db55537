"""Fig. 5 of the reference study, configuration D at R = 60 m: the features on which the model
agrees with the reference (docs/findings.md, "Fig. 5 of the reference") must not be lost
silently by later work.

The reference's figure (its features listed in docs/findings.md) is the yardstick; the
windows are ±3 Hz around where the model has the features today (the fine linear curve,
docs/findings.md): on the front outer wheel ② at 52.9 Hz (the front bridge's 2nd bending,
reference + 53.3 Hz) and ③ at 122.3 Hz (the resilient wheels' modes on the rubber,
reference + 123.5 Hz), both growing; on the front inner wheel the decay at 53.4 Hz (reference
−53.4 Hz). A feature counts if the curve has an extremum of that sign inside its window, not at
the window's edge (a monotonic curve through the window is no feature). The fine curve of
the linear method is within 2 % of max|E| of the time domain at r60 (docs/linear.md).
"""

import numpy as np
import pytest

from tramwear_cli.linear.response import tendency_curve

FEATURES = [
    # (wheel index, name, today's frequency (Hz), sign of E at the feature)
    (0, "front outer ② (bridge 2nd bending)", 52.9, +1),
    (0, "front outer ③ (resilient wheel on the rubber)", 122.3, +1),
    (1, "front inner decay at the bridge's 2nd bending", 53.4, -1),
]
WINDOW_HZ = 3.0


@pytest.mark.parametrize("wheel, name, f0, sign", FEATURES, ids=[f[1] for f in FEATURES])
def test_fig5_feature_of_configuration_d_is_kept(r60_linear, wheel, name, f0, sign):
    f = np.arange(f0 - WINDOW_HZ, f0 + WINDOW_HZ + 1e-9, 0.1)
    e = sign * tendency_curve(r60_linear.lin, wheel, f, r60_linear.inputs)
    k = int(np.argmax(e))
    assert 0 < k < f.size - 1, f"{name}: no extremum within {WINDOW_HZ} Hz of {f0} Hz (largest at the edge, {f[k]:.1f} Hz)"
    assert e[k] > 0.0, f"{name}: E at {f[k]:.1f} Hz has the wrong sign ({sign * e[k]:+.3g})"
