"""Test-only work module whose import waits for a gate file (``TRAMWEAR_GATE``): a worker
process (or the fork server that preloads it) is not ready until the test opens the gate.
The work functions are ``helpers.fake_work``'s."""

import os
import time
from pathlib import Path

from helpers.fake_work import *  # noqa: F401,F403
from helpers.fake_work import SettledState, SimulationFailure  # noqa: F401

_GATE = os.environ.get("TRAMWEAR_GATE")
_deadline = time.monotonic() + 60.0
while _GATE and not Path(_GATE).exists() and time.monotonic() < _deadline:
    time.sleep(0.01)
