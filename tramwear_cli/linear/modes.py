"""Modes of the system linearised at its settled curving state (``linear.jacobian``).

The eigenvalues s of ``[[0, I], [A_q, A_v]]`` with the full nonlinear contact in its tangent
(saturated creep, two-point contact, the creep forces' damping and stiffness): a mode is
``frequency_hz = |s|/2π`` (undamped natural frequency), ``damping_ratio = −Re s/|s|`` and
``growth_rate_1ps = Re s`` (positive: the state is unstable). The free spin angles of
independently rotating wheels give s = 0 (rigid rotations) and are left out, as are the
overdamped real eigenvalues (creep-damped rim motions without oscillation), which are
listed separately as relaxation rates when asked.

Labels name the coordinate group that carries the largest share of the mode's kinetic energy
(``Re(v̄ · M v)`` per coordinate): a body and its motion, or an axle bridge's elastic mode
with its shape ("front bridge, 2nd bending (vertical, antisymmetric)"). Labels are made
unique: a label that two modes share gets the next coordinate group of each, then a count.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import scipy.linalg

from tramwear_cli.vehicle.model import VehicleModel

MIN_FREQUENCY_HZ = 0.05
"""Eigenvalues with |s| below this are rigid rotations (free spin angles)."""

MOTION = {"x": "longitudinal", "y": "lateral", "z": "vertical", "roll": "roll", "pitch": "pitch",
          "yaw": "yaw", "torsion": "torsion", "spin": "spin"}
ORDINAL = {1: "1st", 2: "2nd", 3: "3rd"}


@dataclass(frozen=True)
class InCurveMode:
    frequency_hz: float
    damping_ratio: float
    growth_rate_1ps: float
    label: str
    energy_shares: dict                       # coordinate group -> kinetic-energy share
    contact_motion: dict = field(default_factory=dict)   # wheel -> {lateral, vertical, camber}

    @property
    def decay_time_s(self) -> float:
        return math.inf if self.growth_rate_1ps >= 0 else -1.0 / self.growth_rate_1ps

    def to_dict(self) -> dict:
        return {"frequency_hz": self.frequency_hz, "damping_ratio": self.damping_ratio,
                "growth_rate_1ps": self.growth_rate_1ps, "label": self.label,
                "energy_shares": self.energy_shares, "contact_motion": self.contact_motion}


def eigen(a_q: np.ndarray, a_v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Eigenvalues s and the coordinate parts of the eigenvectors of the first-order system."""
    n = a_q.shape[0]
    system = np.block([[np.zeros((n, n)), np.eye(n)], [a_q, a_v]])
    s, vecs = scipy.linalg.eig(system)
    return s, vecs[:n]


def _group(label: str) -> str:
    """Coordinate group of a dof label: 'front_bridge.mode2' stays, 'front_outer.rim.y' ->
    'front_outer.rim.y', 'carbody.yaw' stays."""
    return label


def _describe_group(group: str, bridge_shapes: dict[int, str]) -> str:
    parts = group.split(".")
    body = " ".join(p.replace("_", " ") for p in parts[:-1])
    coord = parts[-1]
    if coord.startswith("mode"):
        k = int(coord[4:])
        shape = bridge_shapes.get(k, "")
        return f"{body}, {ORDINAL.get(k, f'{k}th')} bending" + (f" ({shape})" if shape else "")
    return f"{body}, {MOTION.get(coord, coord)}"


def bridge_shape_names(model: VehicleModel) -> dict[int, str]:
    """'vertical, antisymmetric' etc. of the bridge's elastic modes (vehicle.axle_bridge)."""
    from tramwear_cli.vehicle.axle_bridge import axle_bridge_modes
    from tramwear_cli.vehicle.parameters import DEFAULT_PARAMETERS

    if model.flexibility not in ("C", "D"):
        return {}
    out = {}
    for m in axle_bridge_modes(DEFAULT_PARAMETERS, model.axle_stiffness_factor, model.flexibility):
        words = m.label.split(":")[0].replace(" bending", "").split(", ")
        out[m.index] = ", ".join(words)
    return out


def unique_labels(shares: list[list[tuple[str, float]]]) -> list[str]:
    """Labels from each mode's coordinate groups sorted by energy share (largest first):
    the dominant group, extended by the next group where two modes share a label, then
    numbered in the given order."""
    depth = [1] * len(shares)
    for _ in range(2):
        labels = [" + ".join(g for g, _ in s[:d]) for s, d in zip(shares, depth)]
        seen: dict[str, list[int]] = {}
        for i, lab in enumerate(labels):
            seen.setdefault(lab, []).append(i)
        dup = [i for idx in seen.values() if len(idx) > 1 for i in idx]
        if not dup:
            return labels
        for i in dup:
            depth[i] = min(depth[i] + 1, len(shares[i]))
    labels = [" + ".join(g for g, _ in s[:d]) for s, d in zip(shares, depth)]
    count: dict[str, int] = {}
    total = {lab: labels.count(lab) for lab in labels}
    out = []
    for lab in labels:
        if total[lab] > 1:
            count[lab] = count.get(lab, 0) + 1
            lab = f"{lab} [{count[lab]} of {total[lab]}]"
        out.append(lab)
    return out


def in_curve_modes(model: VehicleModel, a_q: np.ndarray, a_v: np.ndarray, *,
                   max_frequency_hz: float | None = None) -> list[InCurveMode]:
    """Oscillating modes of the linearised system, sorted by frequency (module docstring)."""
    s, vecs = eigen(a_q, a_v)
    bridge_shapes = bridge_shape_names(model)
    picked = []
    for j in np.argsort(np.abs(s)):
        mag = abs(s[j])
        if mag < 2 * math.pi * MIN_FREQUENCY_HZ or s[j].imag <= 1e-9 * mag:
            continue   # rigid rotation, real (overdamped), or the conjugate twin
        if max_frequency_hz is not None and mag / (2 * math.pi) > max_frequency_hz:
            continue
        picked.append(j)
    shares_all, motions = [], []
    for j in picked:
        v = vecs[:, j]
        e = np.real(np.conj(v) * (model.M @ v))
        e = np.clip(e, 0.0, None)
        e = e / max(e.sum(), 1e-300)
        order = np.argsort(e)[::-1]
        shares_all.append([(_describe_group(model.dof_labels[i], bridge_shapes), float(e[i])) for i in order[:4]])
        motions.append(_contact_motion(model, v))
    labels = unique_labels(shares_all)
    modes = []
    for j, lab, sh, mo in zip(picked, labels, shares_all, motions):
        mag = abs(s[j])
        modes.append(InCurveMode(frequency_hz=float(mag / (2 * math.pi)), damping_ratio=float(-s[j].real / mag),
                                 growth_rate_1ps=float(s[j].real), label=lab,
                                 energy_shares={g: round(x, 3) for g, x in sh}, contact_motion=mo))
    return modes


def _contact_motion(model: VehicleModel, v: np.ndarray) -> dict:
    """Each rim's lateral and vertical displacement (relative to the largest rim
    translation of the mode) and camber (rad per metre of that translation), with phases."""
    rims = np.array([model.rim_map[w] @ v for w in range(4)])   # (4, 6) complex
    ref = np.abs(rims[:, :3]).max()
    if ref <= 0.0:
        return {}
    k = np.unravel_index(np.argmax(np.abs(rims[:, :3])), (4, 3))
    rims = rims * (np.abs(rims[k]) / rims[k]) / ref
    from tramwear_cli.wheels import WHEELS

    out = {}
    for w, name in enumerate(WHEELS):
        out[name] = {key: {"amplitude": round(float(abs(rims[w, i])), 4),
                           "phase_deg": round(float(np.degrees(np.angle(rims[w, i]))), 1)}
                     for key, i in (("lateral", 1), ("vertical", 2), ("camber", 3))}
    return out
