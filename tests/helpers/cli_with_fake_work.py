"""Test-only entry point: the ``tramwear`` CLI with the synthetic work functions.

Used by tests that need a real separate process (interrupt by a signal)."""

import signal
import sys

import tramwear_cli.study.executor as executor
from tramwear_cli.cli import app

executor.DEFAULT_WORK_MODULE = "helpers.fake_work"

if __name__ == "__main__":
    # A test suite started in the background (``cmd &`` without job control) hands its children
    # SIGINT ignored, and Python then keeps it ignored: the interrupt tests would send it in vain.
    signal.signal(signal.SIGINT, signal.default_int_handler)
    sys.exit(app(prog_name="tramwear"))
