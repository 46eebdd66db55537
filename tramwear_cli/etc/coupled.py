"""Evolution tendency of coupled wheels: the solid axle (docs/design.md §2, last paragraphs).

With a solid axle (or wheels coupled by a gearbox) the two wheels of a wheelset turn
together, so the angular phase between their OOR stays fixed and the wear on one wheel
includes the wear caused by the other wheel's OOR. The runs record the wear at every wheel
for OOR on one excited wheel, which gives the wear transfer per order θ

    H[i, j] = Ŵ_i / Â_j     (Ŵ_i: order-θ wear coefficient on wheel i, per revolution,
                             Â_j: coefficient of the OOR on the excited wheel j),

with the coefficients of docs/design.md §2 step 4 (``tramwear_cli.etc.fourier_coefficient``).
Each wheel's coefficients are taken on its own material-angle grid β_w; the simulation
starts every wheel's β at 0 at the same instant (docs/conventions.md, "Material angle"), and
the two wheels of a solid axle keep turning together, so the grids of coupled wheels
coincide up to the small elastic twist of the axle and rubber.

Because the response is linear in the small OOR, wear superposes: for OOR coefficients
``a = (Â_0, Â_1)`` on the two wheels the wear is ``Ŵ = H a`` and the next OOR is
``a − H a`` per revolution. The evolution tendency of wheel i is then

    E_i = −Re(Ŵ_i / Â_i) = −Re(H_ii + H_ij Â_j / Â_i)        (docs/design.md §2 step 4)

which depends on the assumed OOR of the coupled wheel. This module reports three readings:

1. **Given relative phase.** The same polygon (equal amplitude) on both wheels with the
   second wheel's OOR shifted by ψ: ``Â_1 = Â_0 e^{iψ}``, i.e. Δr_1(β) = A0 cos(θβ + ψ) when
   Δr_0(β) = A0 cos(θβ). ψ = 0 (polygons in phase, as after turning both wheels together on
   a lathe) is the default reading.
2. **Worst case over ψ** for each wheel: ``max_ψ E_i = −Re H_ii + |H_ij|`` (equal
   amplitudes). It bounds each wheel separately; the two maxima need not occur at one ψ.
3. **Coupled growth modes**: the eigenvalues λ_k and eigenvectors v_k of H. An OOR pattern
   ``a ∝ v_k`` reproduces itself, ``a − H a = (1 − λ_k) a``, so it grows at
   ``E_k = −Re λ_k`` on both wheels at once. The pattern with the largest E_k is the one
   that repeated revolutions select (power iteration of I − H); its relative amplitude and
   phase between the wheels are returned. With no transfer between the wheels (IRW, H
   diagonal) the modes are the single wheels and E_k = −Re H_kk, the uncoupled ETC.

For independently rotating wheels the phase between the wheels drifts, so only the own
term H_ii is meaningful; the combination is for ``vehicle.wheelset: solid``.
"""

from __future__ import annotations

import math
from typing import NamedTuple, Sequence

import numpy as np
import pandas as pd

from tramwear_cli.etc.tendency import fourier_coefficient
from tramwear_cli.wheels import WHEELSET_WHEELS


def transfer_matrix(rows: pd.DataFrame, order: int, wheels: Sequence[str], *,
                    wear_is_bin_average: bool = True) -> np.ndarray:
    """Wear transfer H[i, j] = Ŵ_i / Â_j (complex, per revolution) of one case and order.

    ``rows``: unit rows (``tramwear_cli.study.columns.UNIT_SCHEMA``) of one case with the
    columns ``excited_wheel``, ``order``, ``wheel``, ``status``, ``wear_m``, ``initial_m``;
    each of ``wheels`` must have been excited at ``order`` and measured on every wheel of
    ``wheels``. ``wear_m`` is the OOR-minus-baseline wear per revolution (m) on the measured
    wheel's grid; ``initial_m`` the excited wheel's initial deviation (m, point values at the
    bin centres). ``wear_is_bin_average`` (default, as the simulation accumulates it,
    docs/conventions.md §3) divides the wear coefficient by sinc(πθ/N).
    Raises ``ValueError`` naming what is missing or failed.
    """
    part = rows[rows["order"] == order]
    n = len(wheels)
    H = np.zeros((n, n), dtype=complex)
    for j, excited in enumerate(wheels):
        exc = part[part["excited_wheel"] == excited]
        own = exc[exc["wheel"] == excited]
        if own.empty:
            raise ValueError(f"order {order}: no run with OOR on {excited} (excite every wheel of {', '.join(wheels)})")
        if (exc["status"] != "ok").any():
            raise ValueError(f"order {order}: the run with OOR on {excited} failed")
        a_hat = fourier_coefficient(np.asarray(own["initial_m"].iloc[0], dtype=float), order)
        if a_hat == 0:
            raise ValueError(f"order {order}: the initial deviation of {excited} has no order-{order} component")
        for i, measured in enumerate(wheels):
            row = exc[exc["wheel"] == measured]
            if row.empty:
                raise ValueError(f"order {order}: the run with OOR on {excited} has no wear of {measured}")
            w_hat = fourier_coefficient(np.asarray(row["wear_m"].iloc[0], dtype=float), order,
                                        bin_average=wear_is_bin_average)
            H[i, j] = w_hat / a_hat
    return H


def tendency_with_phase(H: np.ndarray, psi_rad: float = 0.0, amplitude_ratio: float = 1.0) -> np.ndarray:
    """E of both wheels of a coupled pair for OOR ``Â_1 = ρ e^{iψ} Â_0`` (ρ =
    ``amplitude_ratio``, ψ = ``psi_rad``): E_i = −Re((H a)_i / a_i), a = (1, ρ e^{iψ})
    (module docstring; docs/design.md §2 step 4 with superposed wear)."""
    H = np.asarray(H, dtype=complex)
    if H.shape != (2, 2):
        raise ValueError(f"H must be 2x2 (one wheelset), got shape {H.shape}")
    if not amplitude_ratio > 0.0:
        raise ValueError(f"amplitude_ratio must be > 0, got {amplitude_ratio}")
    a = np.array([1.0, amplitude_ratio * np.exp(1j * psi_rad)])
    return -np.real((H @ a) / a)


def worst_case_tendency(H: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Largest E of each wheel over the relative phase ψ, equal amplitudes on both wheels.

    E_0(ψ) = −Re H_00 − Re(H_01 e^{iψ}) has its maximum −Re H_00 + |H_01| at
    ψ = π − arg H_01; E_1(ψ) = −Re H_11 − Re(H_10 e^{−iψ}) has −Re H_11 + |H_10| at
    ψ = arg H_10 − π. Returns (E_max per wheel, ψ of the maximum in degrees (−180, 180]).
    """
    H = np.asarray(H, dtype=complex)
    if H.shape != (2, 2):
        raise ValueError(f"H must be 2x2 (one wheelset), got shape {H.shape}")
    e_max = np.array([-H[0, 0].real + abs(H[0, 1]), -H[1, 1].real + abs(H[1, 0])])
    psi = np.array([math.pi - np.angle(H[0, 1]), np.angle(H[1, 0]) - math.pi])
    return e_max, _wrap_deg(np.degrees(psi))


def _wrap_deg(deg) -> np.ndarray:
    """Angles in degrees wrapped to (−180, 180]; values within 1e-9° of 0 become 0."""
    d = -((180.0 - np.asarray(deg, dtype=float)) % 360.0) + 180.0
    return np.where(np.abs(d) < 1e-9, 0.0, d)


class GrowthMode(NamedTuple):
    """A self-reproducing OOR pattern of coupled wheels (eigenpair of the transfer H)."""

    evolution_tendency: float
    """E = −Re λ per revolution, the same on every wheel of the pattern; > 0 grows."""
    eigenvalue: complex
    amplitudes: np.ndarray
    """|v_i| / max|v| per wheel (the largest is 1)."""
    phases_deg: np.ndarray
    """arg(v_i / v_0) in degrees (−180, 180]: the OOR phase of each wheel relative to wheel 0
    (0 = polygons in phase, 180 = in anti-phase)."""


def growth_modes(H: np.ndarray) -> list[GrowthMode]:
    """Eigen-decomposition of H, fastest-growing pattern first (module docstring, item 3):
    a ∝ v_k gives a − H a = (1 − λ_k) a, growth E_k = −Re λ_k per revolution."""
    H = np.asarray(H, dtype=complex)
    if H.ndim != 2 or H.shape[0] != H.shape[1]:
        raise ValueError(f"H must be square, got shape {H.shape}")
    lam, vecs = np.linalg.eig(H)
    modes = []
    for k in range(lam.size):
        v = vecs[:, k]
        ref = v[0] if abs(v[0]) > 1e-12 * np.max(np.abs(v)) else v[np.argmax(np.abs(v))]
        rel = v / ref
        modes.append(GrowthMode(float(-lam[k].real), complex(lam[k]), np.abs(v) / np.max(np.abs(v)),
                                _wrap_deg(np.degrees(np.angle(rel)))))
    return sorted(modes, key=lambda m: m.evolution_tendency, reverse=True)


COUPLED_COLUMNS = [
    "case_id", "wheelset", "wheel", "coupled_wheel", "order", "speed_mps", "rolling_radius_m", "frequency_hz",
    "own_tendency", "cross_ratio", "in_phase_tendency", "anti_phase_tendency", "worst_tendency",
    "worst_psi_deg", "mode_tendency", "mode_amplitude", "mode_phase_deg", "second_mode_tendency", "status",
    "reason",
]
"""Columns of :func:`coupled_etc_table`. ``own_tendency`` = −Re H_ii (the uncoupled ETC);
``cross_ratio`` = |H_ij| / |H_ii|; ``in_phase``/``anti_phase`` = E at ψ = 0 / 180°;
``worst`` = max over ψ and its ψ; ``mode_*`` = the fastest-growing coupled pattern (E on
both wheels, this wheel's relative amplitude and its phase relative to the pair's first
wheel); ``second_mode_tendency`` = E of the other coupled pattern."""


def coupled_etc_table(rows: pd.DataFrame, *, wheelsets: dict[str, tuple[str, str]] | None = None,
                      wear_is_bin_average: bool = True) -> pd.DataFrame:
    """Coupled ETC of every case, wheelset and order for which both wheels were excited.

    ``rows``: unit rows of a result store (several cases allowed, column ``case_id``).
    One output row per (case, wheelset, wheel, order) with :data:`COUPLED_COLUMNS`;
    ``frequency_hz = v θ / (2π r)`` with the wheel's mean rolling radius in its own run.
    Orders whose runs failed keep a row with ``status = "failed"`` and the reason.
    """
    wheelsets = WHEELSET_WHEELS if wheelsets is None else wheelsets
    out = []
    if rows.empty:
        return pd.DataFrame(columns=COUPLED_COLUMNS)
    for case_id, case_rows in rows.groupby("case_id", sort=False):
        excited = set(case_rows["excited_wheel"])
        for name, pair in wheelsets.items():
            if not set(pair) <= excited:
                continue
            orders = sorted(set(case_rows.loc[case_rows["excited_wheel"] == pair[0], "order"])
                            & set(case_rows.loc[case_rows["excited_wheel"] == pair[1], "order"]))
            for order in orders:
                out.extend(_pair_rows(case_rows, str(case_id), name, pair, int(order), wear_is_bin_average))
    return pd.DataFrame(out, columns=COUPLED_COLUMNS)


def _pair_rows(rows: pd.DataFrame, case_id: str, wheelset: str, pair: tuple[str, str], order: int,
               wear_is_bin_average: bool) -> list[dict]:
    own_rows = rows[(rows["order"] == order) & (rows["wheel"] == rows["excited_wheel"])]
    base = []
    for i, wheel in enumerate(pair):
        r = own_rows[own_rows["wheel"] == wheel]
        speed = float(r["speed_mps"].iloc[0]) if len(r) else math.nan
        radius = float(r["rolling_radius_m"].iloc[0]) if len(r) else math.nan
        base.append({"case_id": case_id, "wheelset": wheelset, "wheel": wheel, "coupled_wheel": pair[1 - i],
                     "order": order, "speed_mps": speed, "rolling_radius_m": radius,
                     "frequency_hz": speed * order / (2.0 * math.pi * radius)})
    try:
        H = transfer_matrix(rows, order, pair, wear_is_bin_average=wear_is_bin_average)
    except ValueError as exc:
        for b in base:
            b.update({c: math.nan for c in COUPLED_COLUMNS if c not in b}, status="failed", reason=str(exc))
        return base
    in_phase = tendency_with_phase(H, 0.0)
    anti_phase = tendency_with_phase(H, math.pi)
    worst, worst_psi = worst_case_tendency(H)
    mode, second = growth_modes(H)
    for i, b in enumerate(base):
        j = 1 - i
        b.update(
            own_tendency=float(-H[i, i].real),
            cross_ratio=float(abs(H[i, j]) / abs(H[i, i])) if H[i, i] != 0 else math.inf,
            in_phase_tendency=float(in_phase[i]), anti_phase_tendency=float(anti_phase[i]),
            worst_tendency=float(worst[i]), worst_psi_deg=float(worst_psi[i]),
            mode_tendency=mode.evolution_tendency, mode_amplitude=float(mode.amplitudes[i]),
            mode_phase_deg=float(mode.phases_deg[i]), second_mode_tendency=second.evolution_tendency,
            status="ok", reason="",
        )
    return base
