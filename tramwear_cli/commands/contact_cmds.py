"""Contact inspection commands: ``creep`` (creep force–creepage curves of the friction
variants) and ``profiles`` (wheel/rail profiles, contact points and the rolling-radius
difference function). The data come from the contact library; this module only plots.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import List, Optional

import numpy as np
import typer

from tramwear_cli.contact import (
    FRICTION_VARIANTS,
    contact_tables,
    fastsim,
    fastsim_flex_factor,
    hertz,
    polach,
    search_contact,
    touch_point,
    wheelset_geometry,
)
from tramwear_cli.profiles import FLANGEWAY_CLEARANCE_M, load_rail_profile, load_wheel_profile

EXIT_USER_ERROR = 2
STEEL_E_PA = 210e9
STEEL_NU = 0.3
TYPICAL_WHEEL_LOAD_N = 46.1e3
"""Static wheel load of the generic tram (tram-data.md §12.3: 9.42 t axle load)."""
TYPICAL_SPEED_MPS = math.sqrt(0.65 * 60.0)
"""Curving speed at R = 60 m and 0.65 m/s² (22.5 km/h, DESIGN.md §3)."""


def typical_tread_patch(normal_force=TYPICAL_WHEEL_LOAD_N, wheel="baseline", rail="ri60n"):
    """Hertz patch of the centred wheel on its rail at ``normal_force`` (N): (A, B, HertzResult)."""
    tables = contact_tables(load_wheel_profile(wheel), load_rail_profile(rail))
    (p,) = search_contact(tables, 0.0, -50e-6)
    return p.A, p.B, hertz(p.A, p.B, normal_force, STEEL_E_PA, STEEL_NU)


def creep_curves(variants=("I", "II", "III", "IV"), creepages=None, normal_force=TYPICAL_WHEEL_LOAD_N,
                 speed=TYPICAL_SPEED_MPS, grid=20):
    """Lateral creep force coefficient -Fy/N against lateral creepage for each variant:
    FASTSIM with Polach's velocity-dependent law (I, II) or Polach's method (III, IV), and
    for III/IV also FASTSIM with the matched reduced slope (the wear evaluation)."""
    if creepages is None:
        creepages = np.concatenate([np.linspace(0.0, 0.01, 41), np.linspace(0.01, 0.3, 59)[1:]])
    A, B, h = typical_tread_patch(normal_force)
    G = STEEL_E_PA / (2 * (1 + STEEL_NU))
    out = {"creepage": np.asarray(creepages), "a": h.a, "b": h.b, "normal_force": normal_force,
           "speed": speed, "p0": h.max_pressure, "curves": {}}
    for name in variants:
        v = FRICTION_VARIANTS[name]
        fr = (v.A, v.B)
        if v.method == "fastsim":
            f = [-fastsim(h.a, h.b, normal_force, G, STEEL_NU, v.mu0, 0.0, x, 0.0, grid, grid, speed=speed,
                          friction=fr).fy / normal_force for x in creepages]
            out["curves"][name] = {"main": np.array(f)}
        else:
            f = [-polach(h.a, h.b, normal_force, G, STEEL_NU, v.mu0, 0.0, x, 0.0, kA=v.kA, kS=v.kS, friction=fr,
                         speed=speed).fy / normal_force for x in creepages]
            fw = []
            for x in creepages:
                mu = v.mu0 * ((1 - v.A) * math.exp(-v.B * speed * x) + v.A)  # Polach's global-slip mu
                k = fastsim_flex_factor(h.a, h.b, normal_force, G, STEEL_NU, mu, v.kA, v.kS, 0.0, x)
                fw.append(-fastsim(h.a, h.b, normal_force, G, STEEL_NU, mu, 0.0, x, 0.0, grid, grid,
                                   flex_factor=k).fy / normal_force)
            out["curves"][name] = {"main": np.array(f), "fastsim_matched": np.array(fw)}
    return out


def plot_creep(data):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(11, 4.4), constrained_layout=True)
    x = data["creepage"] * 100
    colors = {"I": "C3", "II": "C0", "III": "C2", "IV": "C4"}
    for ax, xmax in zip(axes, (1.0, 30.0)):
        sel = x <= xmax + 1e-9
        for name, c in data["curves"].items():
            v = FRICTION_VARIANTS[name]
            label = f"{name} {v.description}: " + ("FASTSIM, μ(w)" if v.method == "fastsim" else "Polach kA, kS")
            ax.plot(x[sel], c["main"][sel], color=colors.get(name), lw=2.6, alpha=0.55, label=label)
            if "fastsim_matched" in c:
                ax.plot(x[sel], c["fastsim_matched"][sel], color="k", ls="--", lw=0.9,
                        label=f"{name}: FASTSIM with matched slope (wear evaluation)")
        ax.set_xlim(0, xmax)
        ax.set_ylim(bottom=0)
        ax.set_xlabel("lateral creepage ξy (%)")
        ax.set_ylabel("creep force coefficient −Fy / N")
        ax.grid(alpha=0.3)
    axes[0].set_title("small creepage")
    axes[1].set_title("large creepage: falling branch")
    axes[1].legend(fontsize=7.5, loc="lower right")
    fig.suptitle(f"Lateral creep force, tread contact N = {data['normal_force'] / 1e3:.1f} kN, "
                 f"a = {data['a'] * 1e3:.2f} mm, b = {data['b'] * 1e3:.2f} mm, p0 = {data['p0'] / 1e6:.0f} MPa, "
                 f"V = {data['speed'] * 3.6:.1f} km/h (ξx = φ = 0)", fontsize=10)
    return fig


def loaded_contacts(tables, u, tread_overlap=60e-6, flange_start=-0.02):
    """Patches of one wheel at shift u (m), pressed ``tread_overlap`` (m) below the position
    where its tread alone (wheel points s > flange_start) would touch: shows the two-point
    contact that a flange force produces, unlike the kinematic (rigid) touch."""
    w_dr = tables.w_dr.copy()
    s = tables.w_s0 + tables.w_ds * np.arange(len(w_dr))
    w_dr[s < flange_start] = -1.0  # remove the flange: the tread-only wheel
    tread_only = tables._replace(w_dr=w_dr)
    dz = touch_point(tread_only, u).dz - tread_overlap
    return search_contact(tables, u, dz)


def profile_geometry(wheels=("baseline", "case_a"), rail="ri60n", y_max=0.006, n=121):
    """Profiles, the kinematic wheelset geometry (touch points, Delta r) and the loaded
    contact patches of one wheel against the lateral shift, per wheel profile."""
    r = load_rail_profile(rail)
    y = np.linspace(-y_max, y_max, n)
    out = {"rail": r, "y": y, "wheels": {}}
    for name in wheels:
        w = load_wheel_profile(name)
        tables = contact_tables(w, r)
        loaded = [(u, p) for u in y for p in loaded_contacts(tables, u)]
        out["wheels"][name] = {"table": w, "geometry": wheelset_geometry(tables, y), "loaded": loaded}
    return out


def plot_profiles(data):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 3, figsize=(15, 4.6), constrained_layout=True)
    ax = axes[0]
    r = data["rail"]
    ax.fill_between(r.s * 1e3, r.value * 1e3, -45, color="0.85")
    ax.plot(r.s * 1e3, r.value * 1e3, "k", lw=1.2, label=f"rail {r.name}")
    for k, (name, d) in enumerate(data["wheels"].items()):
        w = d["table"]
        ax.plot(w.s * 1e3, -w.value * 1e3, color=f"C{k}", label=f"wheel {name} (r0 = {w.r0 * 1e3:.0f} mm)")
    ax.axvline(0, color="0.5", lw=0.6, ls=":")
    ax.set_xlabel("s (mm, + field side)")
    ax.set_ylabel("z (mm)")
    ax.set_title(f"profiles (flangeway {FLANGEWAY_CLEARANCE_M * 1e3:.0f} mm per side)")
    ax.set_aspect("equal")
    ax.set_xlim(-62, 52)
    ax.set_ylim(-30, 8)
    ax.legend(fontsize=8, loc="lower right")
    y = data["y"] * 1e3
    jump_note = []
    for k, (name, d) in enumerate(data["wheels"].items()):
        g = d["geometry"]
        u = np.array([c[0] for c in d["loaded"]]) * 1e3
        sw = np.array([c[1].s_wheel for c in d["loaded"]]) * 1e3
        axes[1].plot(u, sw, "o", ms=2.5 + 1.5 * (k == 0), mfc="none" if k else f"C{k}", color=f"C{k}",
                     label=f"{name}: patches on the wheel")
        axes[2].plot(y, g.delta_r * 1e3, color=f"C{k}", label=name)
        jump_note.append(f"{name}: {g.delta_r.max() * 1e3:.1f} mm at y = {y[-1]:.1f} mm")
    axes[1].set_xlabel("lateral shift u of the wheel (mm, + closes the flangeway)")
    axes[1].set_ylabel("contact point s on the wheel (mm)")
    axes[1].set_title("patches of a loaded wheel (tread pressed 60 µm)")
    axes[1].legend(fontsize=8, loc="lower left")
    axes[2].set_ylim(-2.0, 2.0)
    axes[2].text(0.02, 0.97, "kinematic flange climb beyond the clearance:\n" + "\n".join(jump_note),
                 transform=axes[2].transAxes, fontsize=7.5, va="top")
    axes[2].set_xlabel("wheelset lateral shift y (mm, towards the left flange)")
    axes[2].set_ylabel("Δr = r_left − r_right (mm)")
    axes[2].set_title("rolling radius difference (kinematic, rigid wheelset)")
    axes[2].legend(fontsize=8, loc="lower right")
    for a in axes[1:]:
        a.grid(alpha=0.3)
        for s in (-1, 1):
            a.axvline(s * FLANGEWAY_CLEARANCE_M * 1e3, color="0.5", lw=0.6, ls=":")
    return fig


def _save(fig, out: Path) -> None:
    import matplotlib.pyplot as plt

    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=130)
    plt.close(fig)
    typer.echo(f"wrote {out}")


def register(app: typer.Typer) -> None:
    @app.command("creep")
    def creep_cmd(
        variant: Optional[List[str]] = typer.Option(None, "--variant", "-v",
                                                   help="Friction variant I, II, III or IV (repeatable; default all)."),
        out: Path = typer.Option(Path("creep.png"), "--out", "-o", help="Output figure (PNG, PDF, SVG)."),
        normal_force_kn: float = typer.Option(TYPICAL_WHEEL_LOAD_N / 1e3, "--normal-force-kn", min=0.1,
                                              help="Wheel load on the tread patch (kN)."),
        speed_kmh: float = typer.Option(TYPICAL_SPEED_MPS * 3.6, "--speed-kmh", min=0.1,
                                        help="Rolling speed for the velocity-dependent friction (km/h)."),
    ):
        """Lateral creep force–creepage curves of the friction variants (centred baseline wheel
        on Ri60N, Hertz patch at the given load)."""
        names = [v.upper() for v in (variant or FRICTION_VARIANTS)]
        bad = [v for v in names if v not in FRICTION_VARIANTS]
        if bad:
            typer.echo(f"error: unknown friction variant(s) {', '.join(bad)}; use {', '.join(FRICTION_VARIANTS)}",
                       err=True)
            raise typer.Exit(code=EXIT_USER_ERROR)
        data = creep_curves(names, normal_force=normal_force_kn * 1e3, speed=speed_kmh / 3.6)
        typer.echo(f"tread patch: N = {data['normal_force'] / 1e3:.1f} kN, a = {data['a'] * 1e3:.2f} mm, "
                   f"b = {data['b'] * 1e3:.2f} mm, p0 = {data['p0'] / 1e6:.0f} MPa, V = {data['speed'] * 3.6:.1f} km/h")
        for name, c in data["curves"].items():
            k = int(np.argmax(c["main"]))
            typer.echo(f"  {name}: peak -Fy/N = {c['main'][k]:.3f} at xi_y = {data['creepage'][k] * 100:.2f} %, "
                       f"{c['main'][-1]:.3f} at {data['creepage'][-1] * 100:.0f} %")
        _save(plot_creep(data), out)

    @app.command("profiles")
    def profiles_cmd(
        out: Path = typer.Option(Path("profiles.png"), "--out", "-o", help="Output figure (PNG, PDF, SVG)."),
        wheel: Optional[List[str]] = typer.Option(None, "--wheel", "-w",
                                                 help="Wheel profile name or file (repeatable; default baseline, case_a)."),
        rail: str = typer.Option("ri60n", "--rail", "-r", help="Rail profile name or file."),
        range_mm: float = typer.Option(6.0, "--range-mm", min=0.5, max=15.0, help="Largest lateral shift (mm)."),
    ):
        """Wheel and rail profiles, contact points against the wheelset lateral shift, and the
        rolling-radius difference function."""
        try:
            data = profile_geometry(tuple(wheel or ("baseline", "case_a")), rail, range_mm * 1e-3)
        except ValueError as exc:
            typer.echo(f"error: {exc}", err=True)
            raise typer.Exit(code=EXIT_USER_ERROR)
        for name, d in data["wheels"].items():
            g = d["geometry"]
            k = np.argmin(np.abs(data["y"] - 0.002))
            typer.echo(f"  {name}: Delta r(2 mm) = {g.delta_r[k] * 1e3:.3f} mm, "
                       f"Delta r({data['y'][-1] * 1e3:.1f} mm) = {g.delta_r[-1] * 1e3:.2f} mm")
        _save(plot_profiles(data), out)
