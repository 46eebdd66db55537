import os
from pathlib import Path
from types import SimpleNamespace

import pytest

# One numba thread per process, as in the workers.
os.environ.setdefault("NUMBA_NUM_THREADS", "1")


# The case cache is off in the test suite: nothing reads or writes the user's cache, and no
# test sees what another computed. Set here, at import, for what runs before any test's
# fixtures (module-scoped stores, environments of subprocesses built at collection); the
# autouse fixture below restores it for each test. The cache's own tests name a folder.
os.environ["TRAMWEAR_CACHE"] = "off"
# Likewise the machine's record of unit costs (study.costs): no test reads or adds to it.
os.environ["TRAMWEAR_COSTS"] = "off"


@pytest.fixture(autouse=True)
def _no_user_case_cache(monkeypatch):
    """Every test starts with the case cache off (``TRAMWEAR_CACHE=off``)."""
    monkeypatch.setenv("TRAMWEAR_CACHE", "off")
    monkeypatch.setenv("TRAMWEAR_COSTS", "off")


@pytest.fixture(scope="session")
def r60_linear():
    """The linearisation ``solver.method: linear`` makes of scenarios/r60.yaml: the Newton
    steady curving state (static estimate, relaxation, Newton; ≈ 1 s with the numba cache
    warm) and ``linearise_state`` there, with one BLAS thread as in ``settle_case``.
    ``SimpleNamespace(case, inputs, lin)``; front outer wheel on tread and flange root, front
    inner on its tread."""
    import numpy as np
    from threadpoolctl import threadpool_limits

    from tramwear_cli.linear.jacobian import linearise_state
    from tramwear_cli.scenario import load_scenario
    from tramwear_cli.simulation.setup import kernel_inputs
    from tramwear_cli.units.settle import steady_curving_state

    scenario = Path(__file__).resolve().parents[1] / "scenarios" / "r60.yaml"
    case = load_scenario(scenario, ["solver.method=linear"]).cases()[0].to_dict()
    inputs = kernel_inputs(case)
    with threadpool_limits(limits=1):
        q, v, steady = steady_curving_state(inputs)
        assert steady, "Newton's method did not reach the r60 steady state"
        lin = linearise_state(inputs, q, v)
    assert np.array_equal(lin.patch_wheel, [0, 0, 1, 2, 3, 3])
    return SimpleNamespace(case=case, inputs=inputs, lin=lin)
