"""Time-domain kernel: wheel–rail contact coupling and the fixed-step integrator.

Equations of motion (track-following frame, docs/design.md §3; ``docs/conventions.md`` §1):

    M q'' + C q' + K q = f_const + sum_w rim_map[w]^T wrench_w(q, q', t)

with the linear structure (suspension, rubber, beam modes, gyroscopic terms) assembled by
``tramwear_cli.vehicle`` and the wheel–rail wrenches fully nonlinear: multi-point contact
search, Hertz per patch, Kalker coefficients, FASTSIM or Polach creep forces, and the KTH wear
of every patch on the FASTSIM grid.

Integrator: velocity Verlet, one force evaluation per step, with the velocity-dependent
forces (creep forces, dampers, gyroscopic terms) evaluated at the predicted end-of-step
velocity ``v + dt a``. Evaluating them at the half-step velocity instead (the plain scheme)
lags them by dt/2: a phase error ω dt/2 of the response that made E first order in dt (7 % at
order 42 on the front outer wheel at dt = 4e-5 s); with the predictor E changes by 0.1 %
between dt = 1e-5 and 8e-5 s. The stiffest terms are the contact's: Hertz (≈ 500–800 Hz on a
rim) and the creep forces acting as dampers on the light rims. Explicitly (``solver.
contact_damping: explicit``) those dampers limit the step to γ dt < 1 (the predictor halves
the plain scheme's limit), and γ grows as the speed falls. By default the contact's velocity
dependence is taken linearly implicitly (``implicit_contact_correction``): the end-of-step
velocity solves ``v' = v_h + dt/2 (a(q', v_p) + A_c (v' - v_p))`` with A_c the contact's part
of ∂a/∂v at the settled state, so the forces are still evaluated in full at every step and
only the correction of their velocity dependence over one step is linearised; the damper
becomes the trapezoidal rule, stable at any step, and the limit moves to Hertz's ω dt < 2.
``linear.stability`` computes the limit of the scheme in use at the settled state of every
case, and a case beyond it fails with the limit in its reason.

All kernels take floats, arrays and the NamedTuple bundles of ``bundles.py`` (indices in
``layout.py``).
"""

from __future__ import annotations

import math

from numba import njit

from tramwear_cli.contact import patch as _patch
from tramwear_cli.contact import search as _search
from tramwear_cli.contact.fastsim import fastsim_kernel
from tramwear_cli.contact.hertz import hertz_from_penetration_kernel
from tramwear_cli.contact.kalker import kalker_coefficients_kernel
from tramwear_cli.contact.friction import polach_global_mu_kernel
from tramwear_cli.contact.polach import fastsim_flex_factor_kernel, polach_kernel
from tramwear_cli.simulation.layout import (
    K_A, K_B, K_DELTA, K_FX, K_FY, K_MZ, K_NORMAL, K_PENETRATION, K_PHI, K_PRESSURE,
    K_RADIUS, K_S_RAIL, K_S_WHEEL, K_SIZE, K_WEAR_DEPTH, K_X_LEAD, K_X_WEAR, K_XI_X, K_XI_Y,
    S_COUNT, S_N_MAX, S_N_MIN, S_N_SUM, S_PATCH_MAX, S_PATCH_SUM, S_PHI_SUM, S_RADIUS_SUM,
    S_XI_X_SUM, S_XI_Y_SUM,
    STATUS_LOSS_OF_CONTACT, STATUS_NAN, STATUS_OK, STATUS_RUNAWAY, STATUS_WHEEL_CLIMB, FASTSIM_FORCES,
)
from tramwear_cli.wear.circumferential import accumulate_arc_kernel
from tramwear_cli.wear.kth import patch_wear_params_kernel

search_contact_kernel = _search.search_contact_kernel
MAX_PATCHES = _patch.MAX_PATCHES
N_SEARCH_FIELDS = _patch.NFIELDS
F_S_WHEEL = _patch.P_S_WHEEL
F_S_RAIL = _patch.P_S_RAIL
F_PENETRATION = _patch.P_PENETRATION
F_DELTA = _patch.P_DELTA
F_RADIUS = _patch.P_RADIUS
F_A = _patch.P_A
F_B = _patch.P_B
F_X_LEAD = _patch.P_X
F_Y_REL = _patch.P_Y
F_Z_REL = _patch.P_Z
search_tables_cached_kernel = _search.search_tables_cached_kernel


@njit(cache=True)
def oor_deviation(ex, w, ramp, beta_c):
    """Radius deviation (m) of wheel w at material angle beta_c (rad), the OOR amplitude
    scaled by ``ramp`` (``bundles.Excitation``): the single harmonic of an ETC unit plus
    the wheel's further harmonics (a measured OOR). Without further harmonics this is the
    single cosine alone, and one further harmonic of phase 0 in place of the single one
    gives the same bits (0.0 + x = x, cos(θβ + 0.0) = cos(θβ))."""
    dr = (ramp * ex.oor_amp[w]) * math.cos(ex.oor_order[w] * beta_c)
    for k in range(ex.oor_harm_count[w]):
        dr += (ramp * ex.oor_harm_amp[w, k]) * math.cos(ex.oor_harm_order[w, k] * beta_c + ex.oor_harm_phase[w, k])
    return dr


@njit(cache=True)
def oor_is_on(ex, w, ramp):
    """Whether wheel w carries an OOR at this ramp factor."""
    return ramp != 0.0 and (ex.oor_amp[w] != 0.0 or ex.oor_harm_count[w] > 0)


@njit(cache=True)
def oor_deviation_rate(ex, w, ramp, beta_c, beta_rate):
    """Rate (m/s) of the radius deviation at the contact: ``oor_deviation`` differentiated
    along the material angle, which passes the contact at ``beta_rate`` (rad/s). The ramp's
    own rate is left out (it changes the amplitude over ≥ 0.05 s, the OOR over < 0.03 s).
    The wheel's further harmonics are differentiated alike (same bits as ``oor_deviation``'s
    rule: one further harmonic of phase 0 in place of the single one gives the same rate)."""
    rate = -(ramp * ex.oor_amp[w]) * ex.oor_order[w] * math.sin(ex.oor_order[w] * beta_c) * beta_rate
    for k in range(ex.oor_harm_count[w]):
        rate += (-(ramp * ex.oor_harm_amp[w, k]) * ex.oor_harm_order[w, k]
                 * math.sin(ex.oor_harm_order[w, k] * beta_c + ex.oor_harm_phase[w, k]) * beta_rate)
    return rate


@njit(cache=True)
def creep_fastsim(need_fields, pm, a, b, normal, G, c11, c22, c23, mu, fA, fB, V, flex, xi_x, xi_y, phi, ws):
    """FASTSIM's (fx, fy, mz) of a patch on the force grid (``pm.force_nx`` × ``pm.force_ny``)
    for the dynamics, and with ``need_fields`` the element fields of the wear grid (``pm.nx``
    × ``pm.ny``) in ``ws.p`` … ``ws.xc`` (the same contact resolved more finely, its forces
    unused). Where the two grids are the same, one call on it."""
    p, q, vs, slip, dx, xc = ws.p, ws.q, ws.vs, ws.slip, ws.dx, ws.xc
    if pm.force_nx == pm.nx and pm.force_ny == pm.ny:
        return fastsim_kernel(a, b, normal, G, c11, c22, c23, mu, fA, fB, V, flex, xi_x, xi_y, phi,
                              pm.nx, pm.ny, p, q, vs, slip, dx, xc)
    forces = fastsim_kernel(a, b, normal, G, c11, c22, c23, mu, fA, fB, V, flex, xi_x, xi_y, phi,
                            pm.force_nx, pm.force_ny, p, q, vs, slip, dx, xc)
    if need_fields:
        fastsim_kernel(a, b, normal, G, c11, c22, c23, mu, fA, fB, V, flex, xi_x, xi_y, phi,
                       pm.nx, pm.ny, p, q, vs, slip, dx, xc)
    return forces


@njit(cache=True)
def creep_forces(pm, a, b, normal, xi_x, xi_y, phi, need_fields, ws):
    """(fx, fy, mz) on the wheel of a patch with semi-axes a, b, normal force and creepages, by
    the case's method (``pm.friction_method``), and with ``need_fields`` FASTSIM's element
    fields of the wear grid in ``ws`` (``creep_fastsim``)."""
    G = pm.shear_modulus
    V = pm.speed
    c11, c22, c23, _ = kalker_coefficients_kernel(a / b, pm.poisson)
    if pm.friction_method == FASTSIM_FORCES:
        return creep_fastsim(need_fields, pm, a, b, normal, G, c11, c22, c23, pm.mu0, pm.fric_A, pm.fric_B, V,
                             1.0, xi_x, xi_y, phi, ws)
    # Polach's method for the forces, FASTSIM with the matching reduced slope and the same
    # friction level for the spin moment and the element fields that the wear model needs
    # (docs/design.md §4). Polach's friction uses the global slip velocity (docs/references.md §4.1).
    mu = polach_global_mu_kernel(pm.mu0, pm.fric_A, pm.fric_B, V, xi_x, xi_y)
    fx, fy = polach_kernel(a, b, normal, G, c11, c22, c23, mu, pm.polach_kA, pm.polach_kS, xi_x, xi_y, phi)
    flex = fastsim_flex_factor_kernel(a, b, normal, G, c11, c22, mu, pm.polach_kA, pm.polach_kS, xi_x, xi_y, phi)
    _, _, mz = creep_fastsim(need_fields, pm, a, b, normal, G, c11, c22, c23, mu, 0.0, 0.0, V, flex,
                             xi_x, xi_y, phi, ws)
    return fx, fy, mz


@njit(cache=True)
def patch_wear(pm, a, b, normal, cos_delta, ws):
    """(radial wear depth per passage (m), its longitudinal position from the contact point (m))
    of a patch whose FASTSIM fields on the wear grid are in ``ws`` (KTH, ``wear.kth``)."""
    # peak (Pa) of FASTSIM's parabolic pressure, 2N/(pi a b): 4/3 of Hertz's
    # (Kalker 1982; docs/references.md §3.3), the pressure the wear map reads
    p_peak = 2.0 * normal / (math.pi * a * b)
    depth, x_wear, _ = patch_wear_params_kernel(ws.p, ws.vs, ws.slip, ws.dx, ws.xc, pm.nx, pm.ny, pm.speed,
                                                pm.hardness, p_peak, pm.wear, ws.p[0:0])  # no per-strip output
    # A layer of normal depth d lowers the profile r(y) at its lateral band by d / cos(delta):
    # the radial measure in which the OOR enters (pen += dr cos delta).
    return depth / cos_delta, x_wear


@njit(cache=True)
def record_patch(rec, normal, a, b, xi_x, xi_y, phi, fx, fy, mz, delta, s_wheel, s_rail, radius, x_lead,
                 depth, x_wear, pen, p0):
    """Fill one patch record (``layout.K_*``; decoded by ``simulation.records``)."""
    rec[K_NORMAL] = normal
    rec[K_A] = a
    rec[K_B] = b
    rec[K_XI_X] = xi_x
    rec[K_XI_Y] = xi_y
    rec[K_PHI] = phi
    rec[K_FX] = fx
    rec[K_FY] = fy
    rec[K_MZ] = mz
    rec[K_DELTA] = delta
    rec[K_S_WHEEL] = s_wheel
    rec[K_S_RAIL] = s_rail
    rec[K_RADIUS] = radius
    rec[K_X_LEAD] = x_lead
    rec[K_WEAR_DEPTH] = depth
    rec[K_X_WEAR] = x_wear
    rec[K_PENETRATION] = pen
    rec[K_PRESSURE] = p0


@njit(cache=True)
def wheel_contact_kernel(w, disp, vel, beta, ramp, st, ex, pm, tables, with_wear, ws):
    """Contact of wheel (rim) ``w`` with its rail.

    disp, vel: the rim's small displacement and its rate, [ux, uy, uz, rx, ry, rz] in the
    track frame (``VehicleModel.rim_map @ q``); beta: rolling angle of the rim (rad) at this
    instant; ramp: factor of the OOR amplitude. From the bundles (``simulation.bundles``):
    ``st.side[w]`` +1 left wheel, -1 right wheel; ``st.rim_centre[w]`` nominal rim-centre
    position (m); ``st.rail_dy[w]``, ``st.rail_dpsi[w]`` lateral position and yaw of the
    track centre line at the wheel (``track.curve.rail_offsets``); the OOR radius deviation
    ``oor_deviation(ex, w, ramp, beta_c)`` at the material angle ``beta_c = beta + x/r`` of
    each contact point (docs/conventions.md §3); ``pm`` parameters; ``tables`` the contact
    tables. with_wear: evaluate the KTH wear of the patches (only needed while wear is
    recorded; it does not act on the dynamics). The wheel's gap cache of the contact search
    is ``ws.cache_gap[w]``, ``ws.cache_state[w]`` (``contact.gap_cache``; the result is that of
    the full search). On an elastic track ``ws.rail_state[w]`` holds the displacement and
    velocity of the rail mass under the wheel, [y, z, dy/dt, dz/dt] (track frame; zeros on a
    rigid track): the search sees the rim relative to the displaced rail, and the creepages
    and the penetration rate take the velocity relative to it (``accelerations_at`` loads the
    rail mass with the reaction).

    Fills ``ws.patches[w, k, K_*]`` for every patch and ``ws.wrench`` (force and moment of
    the rail on the rim about its centre, track frame) and returns the number of patches.

    Kinematics: the velocity of the wheel's material point at the contact point, relative
    to the (fixed) rail, is that of the frame (V along x plus the frame's yaw rate Omega
    about z, acting on the point's position) plus the rim-centre velocity plus the rim's
    angular velocity relative to the frame (spin Omega_s about the tilted axle, plus the
    small rotation rates) crossed with the arm from the rim centre. Creepages are its
    components along x_c and y_c divided by V; spin is the wheel's absolute angular
    velocity along the normal divided by V (the rail does not rotate). Contact frame:
    x_c = x, y_c = (0, cos d, side·sin d), n = (0, -side·sin d, cos d), right-handed
    (docs/conventions.md §1–2, docs/references.md §2.1 signs).
    """
    side = st.side[w]
    centre = st.rim_centre[w]
    search_out = ws.search_out
    patch = ws.patches[w]
    wrench = ws.wrench
    V = pm.speed
    Om = pm.yaw_rate
    Ws = pm.spin_rate
    e_star = pm.e_star
    for i in range(6):
        wrench[i] = 0.0

    # Rail mass under the wheel (elastic track; zeros on a rigid track, where subtracting them
    # leaves every result bit for bit): [y, z, dy/dt, dz/dt] in the track frame.
    rail = ws.rail_state[w]
    u = side * (disp[1] - st.rail_dy[w] - rail[0])
    roll = side * disp[3]
    yaw = side * (disp[5] - st.rail_dpsi[w])
    n_found = search_tables_cached_kernel(tables, u, disp[2] - rail[1], roll, yaw, search_out,
                                          ws.cache_gap[w], ws.cache_state[w])
    oor_on = oor_is_on(ex, w, ramp)
    # Rim centre (absolute, frame coordinates) and the rim's angular velocity relative to the
    # frame: spin about the axle tilted by the rim's roll (rx) and yaw (rz).
    px = centre[0] + disp[0]
    py = centre[1] + disp[1]
    pz = centre[2] + disp[2]
    wx = vel[3] - Ws * disp[5]
    wy = Ws + vel[4]
    wz = vel[5] + Ws * disp[3]
    n_used = 0
    for k in range(n_found):
        delta = search_out[k, F_DELTA]
        sd = math.sin(delta)
        cd = math.cos(delta)
        x_lead = search_out[k, F_X_LEAD]
        radius = search_out[k, F_RADIUS]
        pen = search_out[k, F_PENETRATION]
        pen_rate_oor = 0.0
        if oor_on:
            dr = oor_deviation(ex, w, ramp, beta + x_lead / radius)
            pen_rate_oor = oor_deviation_rate(ex, w, ramp, beta + x_lead / radius, wy) * cd
            pen += dr * cd          # a radial (vertical) radius increase, seen along the normal
            radius += dr
        if pen <= 0.0:
            continue
        A = search_out[k, F_A]
        B = search_out[k, F_B]
        n_hertz, a, b, p0 = hertz_from_penetration_kernel(A, B, pen, e_star)
        if not (n_hertz > 0.0):
            continue
        # Arm from the rim centre to the contact point (track frame).
        rcx = x_lead
        rcy = side * search_out[k, F_Y_REL]
        rcz = search_out[k, F_Z_REL]
        # Velocity of the wheel material point at the contact relative to the rail (frame axes;
        # the rail moves only with its mass on an elastic track).
        vx = V - Om * (py + rcy) + vel[0] + (wy * rcz - wz * rcy)
        vy = Om * (px + rcx) + vel[1] + (wz * rcx - wx * rcz) - rail[2]
        vz = vel[2] + (wx * rcy - wy * rcx) - rail[3]
        # Contact frame.
        ycy = cd
        ycz = side * sd
        nny = -side * sd
        nnz = cd
        # Normal contact damping (docs/simulation.md, "Normal contact"): N = max(0, N_Hertz +
        # c_n dpen/dt). The penetration rate is the approach of the wheel body to the rail in
        # the track frame, relative to the rail surface (at rest on a rigid track): rim-centre velocity and
        # the small roll and yaw rates about the rim centre (spin about the wheel's own axle
        # moves the surface of revolution within itself), plus the OOR passing the contact.
        pen_rate = pen_rate_oor - (nny * (vel[1] - rail[2] + vel[5] * rcx - vel[3] * rcz)
                                   + nnz * (vel[2] - rail[3] + vel[3] * rcy))
        normal = n_hertz + st.contact_damping[w] * pen_rate
        if not (normal > 0.0):
            continue  # the dashpot cannot pull: the wheel lifts off faster than Hertz unloads
        p0 *= normal / n_hertz  # FASTSIM scales the Hertz pressure with the force likewise
        xi_x = vx / V
        xi_y = (vy * ycy + vz * ycz) / V
        phi = ((wy) * nny + (wz + Om) * nnz) / V

        # Only the running surface (tread and flange root) carries the radius deviation;
        # flank wear thins the flange instead and is not evaluated (profiles/regions.py).
        wear_here = with_wear and abs(delta) <= pm.running_max_angle
        fx, fy, mz = creep_forces(pm, a, b, normal, xi_x, xi_y, phi, wear_here, ws)
        depth = 0.0
        x_wear = 0.0
        if wear_here:
            depth, x_wear = patch_wear(pm, a, b, normal, cd, ws)

        # Force of the rail on the wheel (frame axes) and its moment about the rim centre.
        Fx = fx
        Fy = fy * ycy + normal * nny
        Fz = fy * ycz + normal * nnz
        wrench[0] += Fx
        wrench[1] += Fy
        wrench[2] += Fz
        # Moment about the rim centre: arm x force, plus the spin moment mz about the normal.
        wrench[3] += rcy * Fz - rcz * Fy
        wrench[4] += rcz * Fx - rcx * Fz + mz * nny
        wrench[5] += rcx * Fy - rcy * Fx + mz * nnz

        record_patch(patch[n_used], normal, a, b, xi_x, xi_y, phi, fx, fy, mz, delta, search_out[k, F_S_WHEEL],
                     search_out[k, F_S_RAIL], radius, x_lead, depth, x_lead + x_wear, pen, p0)
        n_used += 1
    return n_used


@njit(cache=True)
def load_rail_state(q, v, st, ws, w):
    """Copy the displacement and velocity of the rail mass under wheel w (elastic track,
    ``track.elastic``) into ``ws.rail_state[w]``; nothing on a rigid track."""
    for c in range(2):
        j = st.rail_dof[w, c]
        if j >= 0:
            ws.rail_state[w, c] = q[j]
            ws.rail_state[w, 2 + c] = v[j]


@njit(cache=True)
def _apply_rail_reaction(acc, st, ws, w):
    """The contact force of wheel w acts equal and opposite on its rail mass (lateral and
    vertical components of ``ws.wrench``, the force of the rail on the wheel)."""
    for c in range(2):
        j = st.rail_dof[w, c]
        if j >= 0:
            acc[j] -= ws.wrench[1 + c] * st.rail_inv_mass[w, c]


@njit(cache=True)
def structural_accelerations(q, v, acc, st, ex):
    """acc = M^-1 (f_const - K q - C v) - extra_damping * v: the linear structure alone, over
    the non-zero entries of M^-1 K and M^-1 C (``bundles.sparse_patterns``: same bits as
    the dense product, a tenth of its work with the rubber's Maxwell arms)."""
    ptr, col, AK, AC = st.sq_ptr, st.sq_col, st.sq_k, st.sq_c
    a0 = st.a0
    extra_damping = ex.extra_damping
    for i in range(q.shape[0]):
        s = a0[i] - extra_damping[i] * v[i]
        for e in range(ptr[i], ptr[i + 1]):
            j = col[e]
            s -= AK[e] * q[j] + AC[e] * v[j]
        acc[i] = s


@njit(cache=True)
def rim_motion(st, w, q, v, disp, vel):
    """Rim w's displacement ``disp`` and its rate ``vel`` ([ux, uy, uz, rx, ry, rz], track
    frame) from the state: ``rim_map[w] @ q`` and ``rim_map[w] @ v`` (over its non-zero
    entries)."""
    ptr, col, val = st.rim_ptr, st.rim_col, st.rim_val
    for r in range(6):
        sd = 0.0
        sv = 0.0
        row = 6 * w + r
        for e in range(ptr[row], ptr[row + 1]):
            j = col[e]
            sd += val[e] * q[j]
            sv += val[e] * v[j]
        disp[r] = sd
        vel[r] = sv


@njit(cache=True)
def add_rim_wrench(st, w, wrench, acc):
    """acc += M^-1 rim_map[w]^T wrench: the accelerations of a wrench on rim w (on the
    coordinates it reaches, ``st.bw_row``)."""
    Bw = st.Bw
    for e in range(st.bw_ptr[w], st.bw_ptr[w + 1]):
        i = st.bw_row[e]
        s = 0.0
        for r in range(6):
            s += Bw[w, i, r] * wrench[r]
        acc[i] += s


@njit(cache=True)
def accelerations_at(q, v, t, acc, st, ex, pm, tables, with_wear, ws):
    """acc = M^-1 (f_const - K q - C v + contact) - extra_damping * v; fills the patches of
    every wheel (``ws.patches``) and their rolling angles ``ws.beta`` (rad) at time t."""
    structural_accelerations(q, v, acc, st, ex)
    ramp = 1.0
    if ex.ramp_time > 0.0 and t < ex.ramp_time:
        # Raised-cosine ramp of the OOR amplitude: avoids exciting the structural modes with a
        # step and so shortens the transient before recording.
        ramp = 0.5 - 0.5 * math.cos(math.pi * t / ex.ramp_time)
    disp = ws.disp
    vel = ws.vel
    for w in range(4):
        rim_motion(st, w, q, v, disp, vel)
        ws.beta[w] = pm.spin_rate * t + disp[4] - ex.spin_row0[w]
        load_rail_state(q, v, st, ws, w)
        ws.n_patches[w] = wheel_contact_kernel(w, disp, vel, ws.beta[w], ramp, st, ex, pm, tables,
                                               with_wear and ex.wear_wheels[w] != 0.0, ws)
        add_rim_wrench(st, w, ws.wrench, acc)
        _apply_rail_reaction(acc, st, ws, w)


@njit(cache=True)
def reset_workspace(ws):
    """Zero every buffer: the gap caches become invalid (the first search fills them), so a
    run does not depend on what the workspace held before."""
    ws.acc[:] = 0.0
    ws.vh[:] = 0.0
    ws.vp[:] = 0.0
    ws.search_out[:] = 0.0
    ws.cache_gap[:] = 0.0
    ws.cache_state[:] = 0.0
    ws.patches[:] = 0.0
    ws.n_patches[:] = 0
    ws.wrench[:] = 0.0
    ws.disp[:] = 0.0
    ws.vel[:] = 0.0
    ws.p[:] = 0.0
    ws.q[:] = 0.0
    ws.vs[:] = 0.0
    ws.slip[:] = 0.0
    ws.dx[:] = 0.0
    ws.xc[:] = 0.0
    ws.beta[:] = 0.0
    ws.beta_prev[:] = 0.0
    ws.rail_state[:] = 0.0
    ws.imp_z[:] = 0.0


@njit(cache=True)
def verlet_step(q, v, t, dt, st, ex, pm, tables, with_wear, ws):
    """One step of the velocity Verlet with predicted velocity (module docstring): advances
    (q, v) from t - dt to t; ``ws.acc`` holds the accelerations at the start (in) and at the
    end (out) of the step, ``ws.beta_prev`` the rolling angles at the start."""
    n = q.shape[0]
    acc, vh, vp = ws.acc, ws.vh, ws.vp
    for i in range(n):
        vh[i] = v[i] + 0.5 * dt * acc[i]
        vp[i] = vh[i] + 0.5 * dt * acc[i]  # predicted end-of-step velocity (module docstring)
        q[i] += dt * vh[i]
    for w in range(4):
        ws.beta_prev[w] = ws.beta[w]
    accelerations_at(q, vp, t, acc, st, ex, pm, tables, with_wear, ws)
    for i in range(n):
        v[i] = vh[i] + 0.5 * dt * acc[i]
    if st.imp_rows.shape[0] > 0:
        implicit_contact_correction(v, vp, acc, 0.5 * dt, st, ws)


@njit(cache=True)
def implicit_contact_correction(v, vp, acc, h, st, ws):
    """The end-of-step velocity with the contact's velocity dependence taken implicitly
    (``solver.contact_damping: implicit``, module docstring): ``v`` holds the explicit
    ``v_e = v_h + h a(q', v_p)`` and becomes ``v' = v_h + h (a(q', v_p) + A_c (v' - v_p))``,
    ``A_c`` the contact's part of ∂a/∂v at the settled state. With ``δ = v' - v_p``,
    ``(I - h A_c) δ = v_e - v_p``, whose solution is ``v_e - v_p + G (v_e - v_p)[cols]`` on the
    rows ``A_c`` reaches (``st.imp_gain``, ``simulation.setup.implicit_contact_gain``); the
    end-of-step accelerations follow from ``v' = v_h + h a'``."""
    rows, cols, gain, z = st.imp_rows, st.imp_cols, st.imp_gain, ws.imp_z
    for a in range(rows.shape[0]):
        s = 0.0
        for b in range(cols.shape[0]):
            j = cols[b]
            s += gain[a, b] * (v[j] - vp[j])
        z[a] = s
    inv_h = 1.0 / h
    for a in range(rows.shape[0]):
        i = rows[a]
        v[i] += z[a]
        acc[i] += z[a] * inv_h


@njit(cache=True)
def failure_status(q, v, st, pm, ws, rec, loss_limit, climb_alpha):
    """Status after a step: NaN state, runaway of a bounded coordinate, loss of contact of a
    wheel for more than ``loss_limit`` steps, or wheel climb (the running Y/Q average
    ``rec.climb_state``, updated here with weight ``climb_alpha``, beyond Nadal's limit)."""
    n = q.shape[0]
    for i in range(n):
        if not math.isfinite(q[i]) or not math.isfinite(v[i]):
            return STATUS_NAN
    for i in range(n):
        if st.bounded[i] != 0.0 and abs(q[i]) > 0.5:
            return STATUS_RUNAWAY
    status = STATUS_OK
    for w in range(4):
        n_w = ws.n_patches[w]
        if n_w == 0:
            rec.no_contact_steps[w] += 1
            if rec.no_contact_steps[w] > loss_limit:
                status = STATUS_LOSS_OF_CONTACT
        else:
            rec.no_contact_steps[w] = 0
        # Y: lateral force of the rail pushing the wheel towards the track centre;
        # Q: vertical force. Both from the wheel's patches.
        Y = 0.0
        Q = 0.0
        for k in range(n_w):
            pk = ws.patches[w, k]
            d = pk[K_DELTA]
            Y += pk[K_NORMAL] * math.sin(d) - st.side[w] * pk[K_FY] * math.cos(d)
            Q += pk[K_NORMAL] * math.cos(d) + st.side[w] * pk[K_FY] * math.sin(d)
        if Q > 0.0:
            rec.climb_state[w] += climb_alpha * (Y / Q - rec.climb_state[w])
        if rec.climb_state[w] > pm.nadal_limit:
            status = STATUS_WHEEL_CLIMB
    return status


@njit(cache=True)
def _lay_wear_block(wear_bins, rec, w, start, lo, hi, beta_end):
    """Lay wheel w's held wear evaluation on the circumference over the block's swept
    material interval [start + lo, start + hi] (rolling angles relative to the recording's
    start), each patch at its material angle: its own offset x_wear / r, and the rotation
    from the block's centre to the instant of the evaluation (which the block is centred on)."""
    block_start = rec.block_state[w, 0]
    offset = rec.block_state[w, 1] - block_start
    centring = offset - 0.5 * (beta_end - block_start)
    if offset < 0.0:
        # A block cut short by the end of the recording before its own evaluation: the
        # previous block's wear is laid over this block's material, not again over its own.
        centring = 0.0
    for k in range(rec.hold_count[w]):
        shift = rec.wear_hold[w, k, 1] + centring
        accumulate_arc_kernel(wear_bins[w], start + lo + shift, start + hi + shift, rec.wear_hold[w, k, 0])


@njit(cache=True)
def record_step(ws, rec, target, block_pos, block_len, evaluated):
    """Add the step's contact statistics and lay the wear on the circumference, for every
    wheel still recording (``integrate_kernel``'s docstring): ``block_pos`` is the step's
    position in its wear block of ``block_len`` steps, ``evaluated`` whether the wear was
    evaluated at this step."""
    wear_bins = rec.wear_bins
    record_state = rec.record_state
    beta = ws.beta
    for w in range(4):
        if record_state[w, 2] != 0.0:
            continue
        bprev = ws.beta_prev[w]
        if record_state[w, 1] == 0.0:
            record_state[w, 0] = bprev
            record_state[w, 1] = 1.0
        if block_pos == 0:
            rec.block_state[w, 0] = bprev
        lo = bprev - record_state[w, 0]
        hi = beta[w] - record_state[w, 0]
        done = False
        if hi >= target:
            hi = target
            record_state[w, 1] = 0.0
            record_state[w, 2] = 1.0
            done = True
        if evaluated:   # hold the running-surface patches' wear for the block
            held = 0
            for k in range(ws.n_patches[w]):
                pk = ws.patches[w, k]
                if pk[K_WEAR_DEPTH] > 0.0:
                    rec.wear_hold[w, held, 0] = pk[K_WEAR_DEPTH]
                    rec.wear_hold[w, held, 1] = pk[K_X_WEAR] / pk[K_RADIUS]
                    held += 1
            rec.hold_count[w] = held
            rec.block_state[w, 1] = beta[w]
        if block_pos == block_len - 1 or done:
            # The block ends here (or the recording does, mid-block: a block cut short before
            # its evaluation takes the previous block's, one block in thousands).
            block_lo = rec.block_state[w, 0] - record_state[w, 0]
            if hi > block_lo:
                _lay_wear_block(wear_bins, rec, w, record_state[w, 0], block_lo, hi, beta[w])
        if hi <= lo:
            continue
        frac = (hi - lo) / (beta[w] - bprev)
        n_tot = 0.0
        xi_x = 0.0
        xi_y = 0.0
        phi = 0.0
        rad = 0.0
        n_w = ws.n_patches[w]
        for k in range(n_w):
            pk = ws.patches[w, k]
            nk = pk[K_NORMAL]
            n_tot += nk
            xi_x += nk * pk[K_XI_X]
            xi_y += nk * pk[K_XI_Y]
            phi += nk * pk[K_PHI]
            rad += nk * pk[K_RADIUS]
        s = rec.stats[w]
        s[S_COUNT] += frac
        s[S_N_SUM] += frac * n_tot
        if n_tot < s[S_N_MIN]:
            s[S_N_MIN] = n_tot
        if n_tot > s[S_N_MAX]:
            s[S_N_MAX] = n_tot
        if n_tot > 0.0:
            s[S_XI_X_SUM] += frac * xi_x / n_tot
            s[S_XI_Y_SUM] += frac * xi_y / n_tot
            s[S_PHI_SUM] += frac * phi / n_tot
            s[S_RADIUS_SUM] += frac * rad / n_tot
        s[S_PATCH_SUM] += frac * n_w
        if n_w > s[S_PATCH_MAX]:
            s[S_PATCH_MAX] = n_w


@njit(cache=True)
def _all_recorded(rec):
    """Whether every wheel has recorded its revolutions."""
    for w in range(4):
        if rec.record_state[w, 2] == 0.0:
            return False
    return True


@njit(cache=True, nogil=True)  # releases the GIL: other threads of the process (the pool's queue feeder) run meanwhile
def integrate_kernel(q, v, t_start, n_steps, record_from_step, record_revolutions,
                     st, ex, pm, tables, ws, rec):
    """Advance (q, v) in place by ``n_steps`` steps of ``pm.dt`` from time ``t_start``
    (bundles: ``simulation.bundles``; ``ws`` is reset first, ``rec`` accumulates).

    Recording (wear and contact statistics) starts at step ``record_from_step`` for every
    wheel and ends, per wheel, when its rolling angle has covered ``record_revolutions``
    whole revolutions (the last step is clipped), so every material point of the wheel is
    passed the same number of times; the run ends when every wheel has (before ``n_steps``,
    which leaves a margin for the slowest). ``record_revolutions <= 0`` records nothing.
    rec.record_state[w] = (beta at start, 1 while recording, 1 when done).

    Wear bookkeeping (docs/design.md §2 step 3): the recording is cut into blocks of
    ``pm.wear_every`` steps; the wear is evaluated once per block, at the step that ends
    nearest its middle, and every patch's wear depth per passage is laid on the circumference
    over the material-angle interval swept during the block, centred on the material angle
    of the patch's wear position at the evaluation (``wear.accumulate_arc_kernel``,
    conservative; the blocks tile the recording, so every material point is passed
    ``record_revolutions`` times). With one step per block this is the step-by-step rule.

    Returns (status, steps done). ``rec.last_patches``/``rec.last_n_patches`` hold the
    contact of the final state; ``rec.climb_state[w]`` the running Y/Q average.
    """
    dt = pm.dt
    reset_workspace(ws)
    loss_limit = int(pm.loss_time / dt) + 1
    # Y/Q is averaged exponentially over the climb distance (EN 14363 uses 2 m).
    climb_alpha = min(1.0, pm.speed * dt / pm.climb_distance)
    target = 2.0 * math.pi * record_revolutions
    block_len = max(1, pm.wear_every)
    evaluate_at = (block_len + 1) // 2 - 1   # position in the block whose step ends nearest its middle

    accelerations_at(q, v, t_start, ws.acc, st, ex, pm, tables, False, ws)
    status = STATUS_OK
    step = 0
    while step < n_steps:
        t = t_start + (step + 1) * dt
        # Wear only where it is recorded, once per block (it does not act on the dynamics).
        block_pos = (step + 1 - record_from_step) % block_len
        with_wear = record_revolutions > 0 and step + 1 >= record_from_step and block_pos == evaluate_at
        verlet_step(q, v, t, dt, st, ex, pm, tables, with_wear, ws)
        step += 1
        status = failure_status(q, v, st, pm, ws, rec, loss_limit, climb_alpha)
        if status != STATUS_OK:
            break
        if record_revolutions > 0 and step >= record_from_step:
            record_step(ws, rec, target, block_pos, block_len, with_wear)
            if _all_recorded(rec):
                break   # the steps left were the slowest wheel's margin (runs.recording_steps)
    for w in range(4):
        rec.last_n_patches[w] = ws.n_patches[w]
        for k in range(MAX_PATCHES):
            for f in range(K_SIZE):
                rec.last_patches[w, k, f] = ws.patches[w, k, f]
    return status, step


@njit(cache=True)
def accelerations_kernel(q, v, st, ex, pm, tables, ws):
    """Accelerations ``ws.acc`` (written; also returned) of the state (q, v) at t = 0 (with
    ``ex`` of no OOR: the residual of the steady-state equations, ``linear.steady``);
    ``ws`` is reset first and holds the patches afterwards."""
    reset_workspace(ws)
    accelerations_at(q, v, 0.0, ws.acc, st, ex, pm, tables, False, ws)
    return ws.acc
