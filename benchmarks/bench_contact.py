"""Benchmark of the contact kernels after compilation: FASTSIM calls per second on
10x10, 20x20 and 40x40 grids (Coulomb and Polach's velocity-dependent friction) and
contact searches per second (baseline wheel on Ri60N, yawed and rolled, two patches).

Rates are measured from a numba loop (as the simulation kernel calls them; the figure
that matters) and, for reference, from Python (adds the call/unboxing overhead).

Run: python benchmarks/bench_contact.py
"""

from __future__ import annotations

import time

import numba
import numpy as np

from tramwear_cli.contact import (
    MAX_PATCHES,
    NFIELDS,
    contact_tables,
    fastsim_kernel,
    kalker_coefficients_kernel,
    search_contact_kernel,
)
from tramwear_cli.profiles import load_rail_profile, load_wheel_profile

A, B, N, G, V = 6e-3, 5e-3, 46e3, 80.8e9, 6.24
XI_X, XI_Y, PHI = 1e-4, 1e-3, 0.1


@numba.njit
def _fastsim_loop(n, C11, C22, C23, fB, nx, p, q, vs, sl, dx, xc):
    acc = 0.0
    for k in range(n):  # vary the input slightly so nothing is hoisted
        fx, fy, mz = fastsim_kernel(A, B, N, G, C11, C22, C23, 0.3, 0.4, fB, V, 1.0, XI_X, XI_Y + 1e-12 * k,
                                    PHI, nx, nx, p, q, vs, sl, dx, xc)
        acc += fy
    return acc


@numba.njit
def _search_loop(n, w_s0, w_ds, w_dr, w_d1, w_d2, r_s0, r_ds, r_z, r_d1, r_d2, r0, out):
    acc = 0
    for k in range(n):
        acc += search_contact_kernel(w_s0, w_ds, w_dr, w_d1, w_d2, r_s0, r_ds, r_z, r_d1, r_d2, r0,
                                     5.2e-3 + 1e-12 * k, 2e-4, 1e-3, 0.01, 0.0, out)
    return acc


def _rate(fn, min_time=0.5):
    """Calls per second of fn(n) that makes n calls; fn is warmed up (compiled) first."""
    fn(1)
    n = 16
    while True:
        t0 = time.perf_counter()
        fn(n)
        dt = time.perf_counter() - t0
        if dt >= min_time:
            return n / dt
        n *= 4


def main():
    C11, C22, C23, _ = kalker_coefficients_kernel(A / B, 0.3)
    print(f"FASTSIM (a={A * 1e3:g} mm, b={B * 1e3:g} mm, N={N / 1e3:g} kN, xi_x={XI_X:g}, xi_y={XI_Y:g}, "
          f"phi={PHI:g} 1/m, V={V:g} m/s; partial slip)")
    for n in (10, 20, 40):
        arrs = [np.zeros(n * n) for _ in range(6)]
        for label, fB in (("Coulomb mu=0.3", 0.0), ("Polach mu(w) variant I", 0.4)):
            r = _rate(lambda m: _fastsim_loop(m, C11, C22, C23, fB, n, *arrs))

            def py(m):
                for _ in range(m):
                    fastsim_kernel(A, B, N, G, C11, C22, C23, 0.3, 0.4, fB, V, 1.0, XI_X, XI_Y, PHI, n, n, *arrs)

            rp = _rate(py, 0.2)
            nslip = int(arrs[3].sum())
            print(f"  {n:2d}x{n:<2d} {label:24s} {r:11,.0f} calls/s ({1e6 / r:7.2f} us/call) in numba; "
                  f"{rp:9,.0f} calls/s from Python; {nslip}/{n * n} elements slip")
    rail = load_rail_profile("ri60n")
    for step in (0.1e-3, 0.25e-3):  # library default; the simulation's scan step
        tables = contact_tables(load_wheel_profile("baseline", ds=step), rail)
        out = np.zeros((MAX_PATCHES, NFIELDS))
        args = tables.kernel_args()
        npatch = search_contact_kernel(*args, tables.r0, 5.2e-3, 2e-4, 1e-3, 0.01, 0.0, out)
        r = _rate(lambda m: _search_loop(m, *args, tables.r0, out))

        def py(m):
            for _ in range(m):
                search_contact_kernel(*args, tables.r0, 5.2e-3, 2e-4, 1e-3, 0.01, 0.0, out)

        rp = _rate(py, 0.2)
        print(f"contact search (u=5.2 mm, yaw 10 mrad, roll 1 mrad, {npatch} patches; wheel table "
              f"{len(tables.w_dr)} samples at {tables.w_ds * 1e3:.2f} mm):")
        print(f"  {r:11,.0f} searches/s ({1e6 / r:.2f} us/search) in numba; {rp:9,.0f} searches/s from Python")


if __name__ == "__main__":
    main()
