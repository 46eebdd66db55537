"""The kernel's inputs and outputs as a few NamedTuples (numba passes them as structs).

Each bundle has one job and one builder; a new per-wheel input (e.g. a damping coefficient
per wheel) is one more field in one bundle and one more line in its builder, not a new
argument threaded through every kernel.

- ``Structure``: the linear structure, the wheel geometry and the rail masses of an
  elastic track (per case).
- ``contact.tables.ContactTables``: the wheel and rail profile tables, passed whole.
- ``Params``: the scalar parameters by name, the wear map and the FASTSIM grids (per case).
- ``Excitation``: what drives a run besides the structure: the wheels' out-of-roundness,
  its ramp, the reference of the rolling angles and the extra damping of the relaxation
  (per run).
- ``Workspace``: scratch buffers of one evaluation of the accelerations (per case; every
  run and every ``accelerations_kernel`` call resets it, so results never depend on what
  ran before).
- ``Recorder``: what a run records: wear bins, statistics, failure state, final patches
  (per run).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from tramwear_cli.contact.gap_cache import N_CACHE_FIELDS
from tramwear_cli.contact.patch import MAX_PATCHES, NFIELDS
from tramwear_cli.simulation import layout as L


class Structure(NamedTuple):
    """M^-1-scaled equations of motion and the rims' geometry (n coordinates, 4 wheels)."""

    a0: np.ndarray          # (n,) M^-1 f_const
    AK: np.ndarray          # (n, n) M^-1 K
    AC: np.ndarray          # (n, n) M^-1 C
    Bw: np.ndarray          # (4, n, 6) M^-1 rim_map[w]^T: rim wrench -> accelerations
    rim_map: np.ndarray     # (4, 6, n) q -> rim displacement [ux, uy, uz, rx, ry, rz]
    rim_centre: np.ndarray  # (4, 3) nominal rim centres (m)
    side: np.ndarray        # (4,) +1 left wheel, -1 right wheel
    rail_dy: np.ndarray     # (4,) lateral position of the track centre line at the wheel (m)
    rail_dpsi: np.ndarray   # (4,) its yaw there (rad)
    bounded: np.ndarray     # (n,) 1 for coordinates that must stay small, 0 for free spin angles
    contact_damping: np.ndarray  # (4,) normal damping of each wheel's contact patches, N s/m
    rail_dof: np.ndarray    # (4, 2) int: q index of the rail mass under wheel w (lateral, vertical); -1 rigid track
    rail_inv_mass: np.ndarray  # (4, 2) 1/mass of those rail masses (1/kg); 0 rigid track
    # The same matrices as sparse index lists (``sparse_patterns``; the kernel's products use
    # these). AK and AC are 3 % and 10 % full: the rubber's Maxwell arms (120 of 174
    # coordinates at R = 60 m) couple only to the elements they act on.
    sq_ptr: np.ndarray      # (n + 1,) int: row i's entries of AK and AC are sq_ptr[i]:sq_ptr[i+1]
    sq_col: np.ndarray      # int: their columns, ascending (the union of both patterns)
    sq_k: np.ndarray        # AK there
    sq_c: np.ndarray        # AC there
    rim_ptr: np.ndarray     # (25,) int: row 6 w + r of rim_map has entries rim_ptr[6w+r]:rim_ptr[6w+r+1]
    rim_col: np.ndarray     # int: their columns, ascending
    rim_val: np.ndarray     # rim_map there
    bw_ptr: np.ndarray      # (5,) int: wheel w's rows of Bw with a non-zero entry are
    bw_row: np.ndarray      # bw_row[bw_ptr[w]:bw_ptr[w+1]] (ascending)
    # The contact's velocity dependence taken implicitly (``kernel.implicit_contact_correction``,
    # ``solver.contact_damping: implicit``); empty: the explicit scheme.
    imp_rows: np.ndarray    # int: the coordinates whose accelerations the contact's ∂a/∂v reaches
    imp_cols: np.ndarray    # int: the velocities it depends on
    imp_gain: np.ndarray    # (rows, cols): G of the correction for the run's step

    def with_matrices(self, **dense) -> "Structure":
        """A copy with some dense arrays replaced (``a0``, ``AK``, ``AC``, ``Bw``,
        ``rim_map``) and the sparse lists rebuilt from them."""
        s = self._replace(**dense)
        return s._replace(**sparse_patterns(s.AK, s.AC, s.rim_map, s.Bw))


def sparse_patterns(AK: np.ndarray, AC: np.ndarray, rim_map: np.ndarray, Bw: np.ndarray) -> dict:
    """The sparse fields of ``Structure`` from its dense matrices. Each kept entry is added
    in the order of the dense loop and only exact zeros are left out (x - 0.0 = x), so the
    kernel's products give the same bits as the dense ones."""
    n = AK.shape[0]
    pattern = (AK != 0.0) | (AC != 0.0)
    rows, cols = np.nonzero(pattern)
    rim = rim_map.reshape(4 * 6, n)
    rim_rows, rim_cols = np.nonzero(rim != 0.0)
    bw_rows = [np.flatnonzero(np.any(Bw[w] != 0.0, axis=1)) for w in range(4)]
    index = lambda a: np.ascontiguousarray(a, dtype=np.int64)  # noqa: E731
    return dict(
        sq_ptr=index(np.searchsorted(rows, np.arange(n + 1))), sq_col=index(cols),
        sq_k=_f64(AK[rows, cols]), sq_c=_f64(AC[rows, cols]),
        rim_ptr=index(np.searchsorted(rim_rows, np.arange(4 * 6 + 1))), rim_col=index(rim_cols),
        rim_val=_f64(rim[rim_rows, rim_cols]),
        bw_ptr=index(np.cumsum([0] + [len(r) for r in bw_rows])), bw_row=index(np.concatenate(bw_rows)))


class Params(NamedTuple):
    """The case's scalar inputs by name (SI), the wear map and the FASTSIM grids."""

    speed: float            # V, m/s
    yaw_rate: float         # Omega = V/R, rad/s (0 on straight track)
    spin_rate: float        # Omega_s = V/r0, rad/s
    r0: float               # nominal rolling radius, m
    shear_modulus: float    # G, Pa
    poisson: float          # nu
    e_star: float           # E* = E/(2(1-nu^2)), Pa (Hertz, two equal steel bodies)
    mu0: float              # static friction coefficient
    fric_A: float           # Polach A = mu_inf/mu0
    fric_B: float           # Polach B, s/m
    polach_kA: float        # Polach reduction factor in adhesion
    polach_kS: float        # Polach reduction factor in slip
    friction_method: int    # layout.FASTSIM_FORCES | layout.POLACH_FORCES
    hardness: float         # wheel hardness H, Pa
    dt: float               # time step, s
    nadal_limit: float      # Nadal Y/Q limit of the flange
    climb_distance: float   # running distance over which Y/Q is averaged for the climb check, m
    loss_time: float        # time without any contact at a wheel that ends the run, s
    running_max_angle: float  # largest contact angle of the running surface (tread + root), rad
    wear: np.ndarray        # KTH wear map (``wear.wear_map.WearMap.as_array``)
    nx: int                 # FASTSIM elements along the rolling direction, for the wear
    ny: int                 # and across (``solver.fastsim_grid``)
    force_nx: int           # FASTSIM grid of the creep forces (``solver.force_grid``;
    force_ny: int           # equal to nx, ny by default: one FASTSIM call per patch)
    wear_every: int         # steps per wear evaluation while recording (``solver.wear_sample_mm``)


class Excitation(NamedTuple):
    """Inputs of one run. The out-of-roundness of wheel w is the radius deviation
    ``oor_amp[w] cos(oor_order[w] beta_c) + Σ_k oor_harm_amp[w, k] cos(oor_harm_order[w, k]
    beta_c + oor_harm_phase[w, k])`` at material angle beta_c, ramped in over ``ramp_time``
    (``kernel.oor_deviation``): the single harmonic of an ETC unit plus an arbitrary OOR per
    wheel as a set of harmonics (a measured trace or spectrum, ``excitation.oor``;
    ``tramwear evolve``)."""

    oor_amp: np.ndarray       # (4,) m
    oor_order: np.ndarray     # (4,)
    oor_harm_amp: np.ndarray    # (4, m) m: further harmonics per wheel (a measured OOR), padded
    oor_harm_order: np.ndarray  # (4, m)
    oor_harm_phase: np.ndarray  # (4, m) rad: A cos(θβ + φ)
    oor_harm_count: np.ndarray  # (4,) int: harmonics used of each row
    ramp_time: float          # s; raised-cosine ramp of the OOR from t = 0 (0: none)
    spin_row0: np.ndarray     # (4,) each rim's rotation about its axle at the reference instant
    extra_damping: np.ndarray  # (n,) mass-proportional damping added to each coordinate (1/s)
    wear_wheels: np.ndarray   # (4,) 1.0 where the run evaluates the wheel's wear while recording, 0.0 not


class Workspace(NamedTuple):
    acc: np.ndarray           # (n,)
    vh: np.ndarray            # (n,) half-step velocity
    vp: np.ndarray            # (n,) predicted end-of-step velocity
    search_out: np.ndarray    # (MAX_PATCHES, NFIELDS) contact-search result of one wheel
    cache_gap: np.ndarray     # (4, wheel samples) gap caches of the contact search
    cache_state: np.ndarray   # (4, N_CACHE_FIELDS)
    patches: np.ndarray       # (4, MAX_PATCHES, K_SIZE) patches of the current state
    n_patches: np.ndarray     # (4,) int
    wrench: np.ndarray        # (6,) of one wheel
    disp: np.ndarray          # (6,) rim displacement of one wheel
    vel: np.ndarray           # (6,) and its rate
    p: np.ndarray             # (nx*ny,) FASTSIM element fields
    q: np.ndarray
    vs: np.ndarray
    slip: np.ndarray
    dx: np.ndarray
    xc: np.ndarray
    beta: np.ndarray          # (4,) rolling angles at the current state
    beta_prev: np.ndarray     # (4,) at the previous step
    rail_state: np.ndarray    # (4, 4) rail mass under each wheel: [y, z, dy/dt, dz/dt]; zeros on rigid track
    imp_z: np.ndarray         # (n,) the implicit contact correction of the rows it reaches


class Recorder(NamedTuple):
    wear_bins: np.ndarray        # (4, n_bins) accumulated wear (m)
    record_state: np.ndarray     # (4, 3) beta at start, 1 while recording, 1 when done
    stats: np.ndarray            # (4, S_SIZE)
    climb_state: np.ndarray      # (4,) running Y/Q average
    no_contact_steps: np.ndarray  # (4,) int, steps since the wheel last had contact
    last_patches: np.ndarray     # (4, MAX_PATCHES, K_SIZE) contact of the final state
    last_n_patches: np.ndarray   # (4,) int
    block_state: np.ndarray      # (4, 2) rolling angle at the start of the wear block, and at its evaluation
    wear_hold: np.ndarray        # (4, MAX_PATCHES, 2) the block's evaluated patches: depth (m), angle offset x_wear / r
    hold_count: np.ndarray       # (4,) int: patches held


def new_workspace(n_dof: int, n_wheel_samples: int, nx: int, ny: int) -> Workspace:
    ne = nx * ny
    z = np.zeros
    return Workspace(
        acc=z(n_dof), vh=z(n_dof), vp=z(n_dof), search_out=z((MAX_PATCHES, NFIELDS)),
        cache_gap=z((4, n_wheel_samples)), cache_state=z((4, N_CACHE_FIELDS)),
        patches=z((4, MAX_PATCHES, L.K_SIZE)), n_patches=z(4, dtype=np.int64), wrench=z(6),
        disp=z(6), vel=z(6), p=z(ne), q=z(ne), vs=z(ne), slip=z(ne), dx=z(ne), xc=z(ne),
        beta=z(4), beta_prev=z(4), rail_state=z((4, 4)), imp_z=z(n_dof))


def new_recorder(n_bins: int) -> Recorder:
    stats = np.zeros((4, L.S_SIZE))
    stats[:, L.S_N_MIN] = np.inf
    return Recorder(
        wear_bins=np.zeros((4, n_bins)), record_state=np.zeros((4, 3)), stats=stats,
        climb_state=np.zeros(4), no_contact_steps=np.zeros(4, dtype=np.int64),
        last_patches=np.zeros((4, MAX_PATCHES, L.K_SIZE)), last_n_patches=np.zeros(4, dtype=np.int64),
        block_state=np.zeros((4, 2)), wear_hold=np.zeros((4, MAX_PATCHES, 2)),
        hold_count=np.zeros(4, dtype=np.int64))


def _f64(a) -> np.ndarray:
    return np.ascontiguousarray(a, dtype=np.float64)


def excitation(n_dof: int, oor_amp=None, oor_order=None, ramp_time: float = 0.0,
               spin_row0=None, extra_damping=None, harmonics=None, wear_wheels=None) -> Excitation:
    """An ``Excitation`` with zeros for what is not given (no OOR, no extra damping).
    ``harmonics``: (amplitudes, orders, phases), each (4, m), of further OOR harmonics per
    wheel (``oor_harmonics``); ``wear_wheels``: (4,) booleans, the wheels whose wear the run
    evaluates (default all)."""
    amp, order, phase = harmonics if harmonics is not None else (np.zeros((4, 1)),) * 3
    amp = _f64(np.atleast_2d(amp))
    return Excitation(
        oor_amp=_f64(np.zeros(4) if oor_amp is None else oor_amp),
        oor_order=_f64(np.zeros(4) if oor_order is None else oor_order),
        oor_harm_amp=amp,
        oor_harm_order=_f64(np.broadcast_to(order, amp.shape)),
        oor_harm_phase=_f64(np.broadcast_to(phase, amp.shape)),
        oor_harm_count=np.array([amp.shape[1] if np.any(row != 0.0) else 0 for row in amp], dtype=np.int64),
        ramp_time=float(ramp_time),
        spin_row0=_f64(np.zeros(4) if spin_row0 is None else spin_row0),
        extra_damping=_f64(np.zeros(n_dof) if extra_damping is None else extra_damping),
        wear_wheels=_f64(np.ones(4) if wear_wheels is None else np.asarray(wear_wheels, dtype=bool)))
