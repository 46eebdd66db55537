"""Natural frequencies of a case's model near the ETC peaks.

The model is built from the resolved case as ``tramwear modes`` builds it
(``simulation.vehicle_case.case_modes``; vehicle on the track with the contact linearised
at the static wheel load, ``vehicle_modes``; docs/vehicle_model.md), plus the axle bridge's
component modes. A mode is *near* a peak at f when |f_mode − f| ≤ max(rel·f, Δf), with
Δf = v/(2πr) the frequency step between neighbouring orders (the ETC cannot place a peak
more finely than that) and ``rel`` 10 % by default. Modes of equal frequency (within 0.2 %,
at least 0.1 Hz), such as the front/rear and left/right copies of a wheel or bridge mode, are listed once
with their coordinate names joined by " / ".
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from typing import Any

from tramwear_cli.scenario.schema import CaseModel
from tramwear_cli.simulation.vehicle_case import CaseModes
from tramwear_cli.simulation.vehicle_case import case_modes as vehicle_case_modes

NEAR_RELATIVE = 0.10
"""Relative frequency window of "near" (see module docstring)."""


@dataclass(frozen=True)
class NaturalMode:
    frequency_hz: float
    damping_ratio: float
    name: str
    """Coordinate with the largest kinetic-energy share (e.g. ``front_bridge.mode2``), or
    ``axle bridge component: …`` for the bridge's own modes."""
    label: str
    """Full description (kinetic and strain energy shares)."""


def _same_frequency_hz(f: float) -> float:
    """Modes closer than this (0.2 %, at least 0.1 Hz) count as copies of one mode."""
    return max(0.1, 2e-3 * f)


def natural_modes(case: CaseModel | dict[str, Any]) -> tuple[NaturalMode, ...]:
    """Natural modes of the case's model (``simulation.vehicle_case.case_modes``: vehicle on
    track and axle-bridge component modes), sorted by frequency, modes of equal frequency
    merged (module docstring); cached per model."""
    return _merged(vehicle_case_modes(CaseModel.from_resolved(case)))


@lru_cache(maxsize=64)
def _merged(found: CaseModes) -> tuple[NaturalMode, ...]:
    modes = [NaturalMode(m.frequency_hz, m.damping_ratio, m.coordinate, m.label) for m in found.modes]
    for b in found.bridge:
        modes.append(NaturalMode(b.frequency_hz, math.nan, "axle bridge component mode", b.label))
    groups: list[list[NaturalMode]] = []
    for m in sorted(modes, key=lambda m: m.frequency_hz):
        if groups and m.frequency_hz - groups[-1][0].frequency_hz <= _same_frequency_hz(m.frequency_hz):
            groups[-1].append(m)
        else:
            groups.append([m])
    merged = []
    for group in groups:
        names = list(dict.fromkeys(m.name for m in group))
        merged.append(NaturalMode(group[0].frequency_hz, group[0].damping_ratio, " / ".join(names), group[0].label))
    return tuple(merged)


def modes_near(modes, frequency_hz: float, step_hz: float, *, relative: float = NEAR_RELATIVE,
               limit: int = 3) -> list[NaturalMode]:
    """The ``limit`` modes closest to ``frequency_hz`` within the window of the module docstring."""
    window = max(relative * frequency_hz, step_hz)
    near = [m for m in modes if abs(m.frequency_hz - frequency_hz) <= window]
    return sorted(near, key=lambda m: abs(m.frequency_hz - frequency_hz))[:limit]


def format_modes(modes) -> str:
    """``65.7 Hz front_bridge.mode2; 79.4 Hz front_inner.rim.yaw`` (or ``none``)."""
    if not modes:
        return "none within the window"
    return "; ".join(f"{m.frequency_hz:.1f} Hz {m.name}" for m in modes)
