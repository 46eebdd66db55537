"""The wheel–rail coupling of the simulation kernel on its own (issue 10).

``wheel_contact_kernel`` against the rigid-body kinematics of a wheel rolling on a straight
rail, worked out by hand for states with one displacement at a time, and the wrench it
assembles against the sum of its own patch forces; the integrator's failure statuses each
produced by a real input; the kernel without JIT on a short run.
"""

import dataclasses
import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from tramwear_cli.contact.search import search_contact
from tramwear_cli.scenario import load_scenario
from tramwear_cli.simulation import layout as L
from tramwear_cli.simulation.runs import run
from tramwear_cli.simulation.setup import kernel_inputs
from tramwear_cli.linear.steady import accelerations
from tramwear_cli.units.settle import static_estimate

from helpers.wheel_on_rail import DROP_M, straight_inputs, wheel_contact

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def straight():
    return straight_inputs()


def _contact(inputs, disp, vel, w=0):
    """Patches (n, K_SIZE) and wrench of wheel w at rim displacement/velocity (disp, vel)."""
    return wheel_contact(inputs, disp, vel, w)


def test_straight_case_is_the_left_wheel(straight):
    assert straight.structure.side[0] == 1.0 and straight.params.yaw_rate == 0.0


def test_lateral_offset_gives_the_rolling_radius_creepage(straight):
    """Wheel shifted sideways, turning at V/r0: it rolls on radius r, so its contact point
    moves back at V r/r0 and xi_x = (r0 - r)/r0; no lateral creepage (no yaw, no motion)."""
    r0 = straight.params.r0
    for y in (0.0, 2e-3, -1e-3):
        patches, _ = _contact(straight, [0, y, -DROP_M, 0, 0, 0], np.zeros(6))
        assert len(patches) == 1
        r = patches[0, L.K_RADIUS]
        assert patches[0, L.K_XI_X] == pytest.approx((r0 - r) / r0, rel=1e-9, abs=1e-15)
        assert abs(patches[0, L.K_XI_Y]) < 1e-12


def test_spin_from_the_contact_angle(straight):
    """Spin creepage of a wheel turning at V/r0 about its axle: the component of the angular
    velocity along the normal n = (0, -sin d, cos d) (left wheel) over V, -sin(d)/r0; on the
    1:20 tread d is close to atan(1/20)."""
    r0 = straight.params.r0
    patches, _ = _contact(straight, [0, 0, -DROP_M, 0, 0, 0], np.zeros(6))
    d = patches[0, L.K_DELTA]
    assert abs(d - math.atan(1 / 20)) < 0.02
    assert patches[0, L.K_PHI] == pytest.approx(-math.sin(d) / r0, rel=1e-12)


def test_pure_yaw_gives_lateral_creepage(straight):
    """Yaw psi (nose left): the rim's rolling velocity V r/r0 points along the yawed heading,
    so the contact point slides sideways at -V psi: xi_y = -psi, up to the tread's contact
    angle and the radius change (cos d, r/r0: < 1 %)."""
    for psi in (2e-3, -2e-3):
        patches, _ = _contact(straight, [0, 0, -DROP_M, 0, 0, psi], np.zeros(6))
        assert patches[0, L.K_XI_Y] == pytest.approx(-psi, rel=0.01)
        assert abs(patches[0, L.K_XI_X]) < 1e-3 * abs(psi) + 1e-4


def test_pure_roll_tilts_the_spin_axis_and_its_rate_moves_the_contact(straight):
    """Roll angle phi_r tilts the spin axis to (0, cos phi_r, sin phi_r): spin creepage
    (-sin d cos phi_r + cos d sin phi_r)/r0 to first order in phi_r; a roll rate w_x about the
    rim centre moves the contact point (r below it) laterally at w_x r: xi_y = w_x r cos d / V
    plus its vertical part along y_c (r0 sin d w_x rcy / V, small)."""
    r0 = straight.params.r0
    V = straight.params.speed
    roll = 5e-3
    patches, _ = _contact(straight, [0, 0, -DROP_M, roll, 0, 0], np.zeros(6))
    d = patches[0, L.K_DELTA]
    assert patches[0, L.K_PHI] == pytest.approx((-math.sin(d) + roll * math.cos(d)) / r0, rel=1e-9)
    rate = 0.05  # rad/s
    patches, _ = _contact(straight, [0, 0, -DROP_M, 0, 0, 0], [0, 0, 0, rate, 0, 0])
    d = patches[0, L.K_DELTA]
    r = patches[0, L.K_RADIUS]
    assert patches[0, L.K_XI_Y] == pytest.approx(rate * r * math.cos(d) / V, rel=0.06)


def test_wrench_is_the_sum_of_the_patch_forces_and_their_moments(straight):
    """Flange and tread in contact (wheel shifted 7 mm towards the flange side): the wrench
    is sum over patches of fx x_c + fy y_c + N n, and its moment about the rim centre that of
    these forces at the contact points (positions from the Python contact search) plus the
    spin moment mz n."""
    disp = [0, 7e-3, -DROP_M, 0, 0, 1e-3]
    patches, wrench = _contact(straight, disp, np.zeros(6))
    assert len(patches) >= 2
    found = search_contact(straight.tables, u=disp[1], dz=disp[2], yaw=disp[5])
    force = np.zeros(3)
    moment = np.zeros(3)
    for rec in patches:
        d = rec[L.K_DELTA]
        yc = np.array([0.0, math.cos(d), math.sin(d)])
        n = np.array([0.0, -math.sin(d), math.cos(d)])
        f = rec[L.K_FX] * np.array([1.0, 0, 0]) + rec[L.K_FY] * yc + rec[L.K_NORMAL] * n
        p = min(found, key=lambda c: abs(c.s_wheel - rec[L.K_S_WHEEL]))
        arm = np.array([p.x, p.y, p.z])
        force += f
        moment += np.cross(arm, f) + rec[L.K_MZ] * n
    assert wrench[:3] == pytest.approx(force, rel=1e-12, abs=1e-9)
    assert wrench[3:] == pytest.approx(moment, rel=1e-9, abs=1e-9)
    assert wrench[2] > 0.0 and wrench[1] < 0.0  # rail pushes up and back towards the track centre


# --- failure statuses of the integrator, each from a real input ----------------------------

@pytest.fixture(scope="module")
def r60():
    inputs = kernel_inputs(load_scenario(ROOT / "scenarios/r60.yaml").cases()[0].to_dict())
    return inputs, static_estimate(inputs)


def test_nan_state_ends_the_run(r60):
    inputs, q = r60
    v = np.zeros_like(q)
    v[inputs.model.dof_index("carbody.y")] = np.nan
    out = run(inputs, q, v, 5)
    assert out.status == L.STATUS_NAN and out.steps == 1


def test_runaway_ends_the_run(r60):
    inputs, q = r60
    q = q.copy()
    q[inputs.model.dof_index("carbody.yaw")] = 0.6  # beyond the small-rotation range
    out = run(inputs, q, np.zeros_like(q), 5)
    assert out.status == L.STATUS_RUNAWAY and out.steps == 1


def test_lifted_vehicle_loses_contact(r60):
    """Lifted 50 mm it falls for 0.1 s: no wheel touches within the 0.02 s limit."""
    inputs, q = r60
    q = q.copy()
    for label in ("carbody.z", "frame.z", "front_bridge.z", "rear_bridge.z"):
        q[inputs.model.dof_index(label)] += 0.05
    limit = int(inputs.params.loss_time / inputs.dt) + 1
    out = run(inputs, q, np.zeros_like(q), limit + 50)
    assert out.status == L.STATUS_LOSS_OF_CONTACT and out.steps == limit + 1


def _y_over_q(inputs, patches, n_patches, w):
    side = inputs.structure.side[w]
    Y = Q = 0.0
    for rec in patches[w, :n_patches[w]]:
        d = rec[L.K_DELTA]
        Y += rec[L.K_NORMAL] * math.sin(d) - side * rec[L.K_FY] * math.cos(d)
        Q += rec[L.K_NORMAL] * math.cos(d) + side * rec[L.K_FY] * math.sin(d)
    return Y / Q


def test_wheel_climb_at_the_nadal_limit(r60):
    """The largest Y/Q of the wheels after one step from the static estimate (from their
    patches, evaluated here): with the climb distance shorter than a step (no averaging) the
    run stops when Nadal's limit is below that Y/Q, and goes on when it is above."""
    inputs, q = r60
    out = run(inputs, q, np.zeros_like(q), 1)
    yq = max(_y_over_q(inputs, out.patches, out.n_patches, w) for w in range(4))
    assert yq > 0.1
    for limit, status in ((0.5 * yq, L.STATUS_WHEEL_CLIMB), (2.0 * yq, L.STATUS_OK)):
        changed = dataclasses.replace(inputs, params=inputs.params._replace(climb_distance=1e-9, nadal_limit=limit))
        assert run(changed, q, np.zeros_like(q), 1).status == status


def test_accelerations_leave_no_trace_in_the_workspace(r60):
    """The shared workspace is reset by every call: same state, same bits, whatever ran."""
    inputs, q = r60
    v = np.zeros_like(q)
    a1 = accelerations(inputs, q, v)
    run(inputs, q, v, 3)
    accelerations(inputs, q + 1e-4, v)
    assert np.array_equal(accelerations(inputs, q, v), a1)


# --- the kernel without JIT ---------------------------------------------------------------

_SHORT_RUN = """
import sys, numpy as np
from tramwear_cli.scenario import load_scenario
from tramwear_cli.simulation.setup import kernel_inputs
from tramwear_cli.simulation.runs import run
from tramwear_cli.units.settle import static_estimate
inputs = kernel_inputs(load_scenario("scenarios/r60.yaml").cases()[0].to_dict())
q = static_estimate(inputs)
amp = np.array([1e-6, 0, 0, 0])
out = run(inputs, q, 0 * q, 8, oor_amp=amp, oor_order=np.full(4, 20.0), record_from_step=4, revolutions=1)
np.savez(sys.argv[1], q=out.q, v=out.v, wear=out.wear, stats=out.stats, status=out.status)
"""


def test_kernel_without_jit_matches_the_compiled_one(tmp_path):
    results = {}
    for jit in ("0", "1"):
        path = tmp_path / f"jit{jit}.npz"
        env = dict(os.environ, NUMBA_DISABLE_JIT=jit)
        subprocess.run([sys.executable, "-c", _SHORT_RUN, str(path)], cwd=ROOT, env=env, check=True,
                       capture_output=True, timeout=600)
        results[jit] = np.load(path)
    a, b = results["0"], results["1"]
    assert int(a["status"]) == int(b["status"]) == L.STATUS_OK
    assert a["q"] == pytest.approx(b["q"], rel=1e-9, abs=1e-15)
    assert a["v"] == pytest.approx(b["v"], rel=1e-7, abs=1e-12)
    assert a["wear"].sum() > 0.0
    assert a["wear"] == pytest.approx(b["wear"], rel=1e-6, abs=1e-20)
