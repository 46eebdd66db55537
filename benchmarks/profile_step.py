"""Where one time-domain step goes: a per-function profile of the kernel at the r60 state.

    python benchmarks/profile_step.py [--order 20] [--repeat 2000] [--set KEY=VALUE]

Settles the r60 baseline case (R = 60 m, configuration D, friction I), runs a few hundred
steps with the OOR of ``--order`` on the front outer wheel so that the workspace holds a
recording state, and then times each part of a step on that state in compiled loops of
``--repeat`` calls (no Python in between), median of 5 such loops:

- the structural product (M^-1 K q, M^-1 C v, the rim maps and the wrench maps);
- per wheel: the contact search, the whole contact (search, Hertz, Kalker, creep forces)
  without and with the KTH wear quadrature, and FASTSIM and the wear quadrature alone on
  each of the wheel's patches;
- one whole step without and with wear (of every wheel, and of the wheels a unit on the front
  outer wheel evaluates, ``solver.wear_wheels``), and a recording step on average (the wear
  is evaluated every ``solver.wear_sample_mm`` of rolling: every step at R = 60 m).

Prints a table in µs per call and the share of a recording step. Whole-process figures
(compile time, a unit's wall time) come from ``bench_work_unit.py``.
"""

from __future__ import annotations

import argparse
import math
import time
from pathlib import Path

import numpy as np
from numba import njit

from tramwear_cli.contact.fastsim import fastsim_kernel
from tramwear_cli.contact.kalker import kalker_coefficients_kernel
from tramwear_cli.scenario import load_scenario
from tramwear_cli.scenario.schema import CaseModel
from tramwear_cli.simulation import kernel as K
from tramwear_cli.simulation import layout as L
from tramwear_cli.simulation.bundles import excitation
from tramwear_cli.simulation.runs import run
from tramwear_cli.units.recipes import unit_wear_wheels
from tramwear_cli.units.settle import settle_case
from tramwear_cli.wear.kth import patch_wear_params_kernel

ROOT = Path(__file__).resolve().parents[1]
WHEELS = ("front_outer", "front_inner", "rear_outer", "rear_inner")


@njit(cache=True)
def _loop_structure(n_calls, q, v, st, ex, pm, tables, ws):
    """The structural part of ``accelerations_at``: everything but the contact kernels."""
    acc = ws.acc
    for _ in range(n_calls):
        K.structural_accelerations(q, v, acc, st, ex)
        for w in range(4):
            K.rim_motion(st, w, q, v, ws.disp, ws.vel)
            K.add_rim_wrench(st, w, ws.wrench, acc)
    return acc[0]


@njit(cache=True)
def _loop_dense_structure(n_calls, q, v, st, ex, pm, tables, ws):
    """The same products over the dense matrices, as the kernel computed them before
    ``bundles.sparse_patterns`` (for the before/after figure in one sitting)."""
    acc = ws.acc
    n = q.shape[0]
    for _ in range(n_calls):
        for i in range(n):
            s = st.a0[i] - ex.extra_damping[i] * v[i]
            for j in range(n):
                s -= st.AK[i, j] * q[j] + st.AC[i, j] * v[j]
            acc[i] = s
        for w in range(4):
            for r in range(6):
                sd = 0.0
                sv = 0.0
                for j in range(n):
                    sd += st.rim_map[w, r, j] * q[j]
                    sv += st.rim_map[w, r, j] * v[j]
                ws.disp[r] = sd
                ws.vel[r] = sv
            for i in range(n):
                s = 0.0
                for r in range(6):
                    s += st.Bw[w, i, r] * ws.wrench[r]
                acc[i] += s
    return acc[0]


@njit(cache=True)
def _loop_search(n_calls, w, u, dz, roll, yaw, tables, ws):
    n = 0
    for _ in range(n_calls):
        n += K.search_tables_cached_kernel(tables, u, dz, roll, yaw, ws.search_out, ws.cache_gap[w],
                                           ws.cache_state[w])
    return n


@njit(cache=True)
def _loop_contact(n_calls, w, disp, vel, beta, st, ex, pm, tables, with_wear, ws):
    n = 0
    for _ in range(n_calls):
        n += K.wheel_contact_kernel(w, disp, vel, beta, 1.0, st, ex, pm, tables, with_wear, ws)
    return n


@njit(cache=True)
def _loop_fastsim(n_calls, a, b, normal, G, nu, mu0, fA, fB, V, xi_x, xi_y, phi, nx, ny, ws):
    c11, c22, c23, _ = kalker_coefficients_kernel(a / b, nu)
    s = 0.0
    for _ in range(n_calls):
        fx, fy, mz = fastsim_kernel(a, b, normal, G, c11, c22, c23, mu0, fA, fB, V, 1.0, xi_x, xi_y, phi,
                                    nx, ny, ws.p, ws.q, ws.vs, ws.slip, ws.dx, ws.xc)
        s += fx
    return s


@njit(cache=True)
def _loop_wear(n_calls, nx, ny, V, hardness, p_peak, wear, ws):
    s = 0.0
    for _ in range(n_calls):
        d, x, _ = patch_wear_params_kernel(ws.p, ws.vs, ws.slip, ws.dx, ws.xc, nx, ny, V, hardness, p_peak,
                                           wear, ws.p[0:0])
        s += d
    return s


@njit(cache=True)
def _loop_step(n_calls, q, v, t, dt, st, ex, pm, tables, with_wear, ws):
    for i in range(n_calls):
        K.verlet_step(q, v, t + (i + 1) * dt, dt, st, ex, pm, tables, with_wear, ws)
    return q[0]


def _time(fn, *args, repeat: int) -> float:
    """Median over 5 loops of the µs per call of ``fn(repeat, *args)``."""
    fn(2, *args)  # compile / load
    runs = []
    for _ in range(5):
        t0 = time.perf_counter()
        fn(repeat, *args)
        runs.append((time.perf_counter() - t0) / repeat * 1e6)
    return float(np.median(runs))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--order", type=int, default=20)
    parser.add_argument("--repeat", type=int, default=2000)
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    args = parser.parse_args()

    case = load_scenario(ROOT / "scenarios/r60.yaml", overrides=args.set).cases()[0].to_dict()
    settled = settle_case(case, baseline=False)
    inputs = settled.inputs(case)   # at the step the case settled with (solver.time_step_s: auto)
    st, pm, tables, ws = inputs.structure, inputs.params, inputs.tables, inputs.workspace
    amp = np.zeros(4)
    amp[0] = 1e-6
    order = np.full(4, float(args.order))
    out = run(inputs, settled.q, settled.v, 400, oor_amp=amp, oor_order=order)
    q, v = out.q.copy(), out.v.copy()
    ex = excitation(inputs.model.n_dof, amp, order, 0.0, inputs.spin_row @ settled.q)
    K.accelerations_kernel(q, v, st, ex, pm, tables, ws)   # fills ws at (q, v)
    r = args.repeat
    rows = []

    def row(name, us, per_step=1):
        rows.append((name, us, us * per_step))

    row("structure (M^-1 K q, M^-1 C v, rim and wrench maps), sparse", _time(_loop_structure, q, v, st, ex, pm, tables, ws, repeat=r))
    row("  the same, dense (before)", _time(_loop_dense_structure, q, v, st, ex, pm, tables, ws, repeat=r))
    contact_total = [0.0, 0.0]
    for w, name in enumerate(WHEELS):
        disp = st.rim_map[w] @ q
        vel = st.rim_map[w] @ v
        rail = ws.rail_state[w]
        side = st.side[w]
        u = side * (disp[1] - st.rail_dy[w] - rail[0])
        roll, yaw = side * disp[3], side * (disp[5] - st.rail_dpsi[w])
        beta = disp[4] - ex.spin_row0[w]   # at t = 0
        row(f"{name}: contact search", _time(_loop_search, w, u, disp[2] - rail[1], roll, yaw, tables, ws, repeat=r))
        for j, wear in enumerate((False, True)):
            us = _time(_loop_contact, w, disp, vel, beta, st, ex, pm, tables, wear, ws, repeat=r)
            contact_total[j] += us
            row(f"{name}: whole contact, {'with' if wear else 'without'} wear", us)
        n_patches = K.wheel_contact_kernel(w, disp, vel, beta, 1.0, st, ex, pm, tables, True, ws)
        for k in range(n_patches):
            rec = ws.patches[w, k].copy()
            fs = _time(_loop_fastsim, rec[L.K_A], rec[L.K_B], rec[L.K_NORMAL], pm.shear_modulus, pm.poisson,
                       pm.mu0, pm.fric_A, pm.fric_B, pm.speed, rec[L.K_XI_X], rec[L.K_XI_Y],
                       rec[L.K_PHI], pm.nx, pm.ny, ws, repeat=r)
            label = f"{name}: patch {k} ({math.degrees(rec[L.K_DELTA]):.0f} deg, {rec[L.K_NORMAL] / 1e3:.1f} kN)"
            row(f"{label} FASTSIM {pm.nx}x{pm.ny}", fs)
            if abs(rec[L.K_DELTA]) <= pm.running_max_angle:
                p_peak = 2.0 * rec[L.K_NORMAL] / (math.pi * rec[L.K_A] * rec[L.K_B])
                row(f"{label} wear quadrature", _time(_loop_wear, pm.nx, pm.ny, pm.speed, pm.hardness,
                                                       p_peak, pm.wear, ws, repeat=r))
    dt = inputs.dt
    step = [_time(_loop_step, q.copy(), v.copy(), 0.0, dt, st, ex, pm, tables, wear, ws, repeat=r)
            for wear in (False, True)]
    # what a unit on the front outer wheel evaluates (solver.wear_wheels)
    measured = unit_wear_wheels(CaseModel.from_resolved(case), "front_outer")
    ex_unit = excitation(inputs.model.n_dof, amp, order, 0.0, inputs.spin_row @ settled.q, wear_wheels=measured)
    step_unit = _time(_loop_step, q.copy(), v.copy(), 0.0, dt, st, ex_unit, pm, tables, True, ws, repeat=r)
    unit_wheels = ", ".join(name for name, m in zip(WHEELS, measured) if m)
    print(f"r60 front_outer order {args.order}, wear grid {pm.nx}x{pm.ny}, force grid {pm.force_nx}x{pm.force_ny}, "
          f"dt {dt:g} s, wear every {pm.wear_every} steps while recording, {inputs.model.n_dof} coordinates; "
          f"µs per call, median of 5 loops of {r} calls")
    width = max(len(name) for name, _, _ in rows) + 2
    for name, us, _ in rows:
        print(f"  {name:<{width}} {us:8.2f}")
    print(f"  {'4 wheels, whole contact without / with wear':<{width}} {contact_total[0]:8.2f} / {contact_total[1]:.2f}")
    print(f"  {'one step without / with wear (verlet_step)':<{width}} {step[0]:8.2f} / {step[1]:.2f}")
    print(f"  {'  of which outside the contact (structure, integrator)':<{width}} "
          f"{step[0] - contact_total[0]:8.2f} / {step[1] - contact_total[1]:.2f}")
    print(f"  {'  with the wear of ' + unit_wheels + ' only (wear_wheels)':<{width}} {step_unit:8.2f}")
    k = max(1, pm.wear_every)
    recording = step[0] + (step[1] - step[0]) / k
    recording_unit = step[0] + (step_unit - step[0]) / k
    print(f"  {'a recording step on average (wear every ' + str(k) + ' steps)':<{width}} {recording:8.2f}"
          f"   of a unit: {recording_unit:.2f}")


if __name__ == "__main__":
    main()
