#!/usr/bin/env python3
"""Plots of a `beltlab study` table (study.json) as PNG files in an output folder.

    /usr/bin/python3 scripts/plot_study.py study_seed000/study.json study_seed000/plots

seed000: the six roll forces of the middle panel against the pipe rotation angle, one plot per
case (seed 000). seed001: load ratio against belt speed with the Krause-Hettler value (seed 001
fig. 3); middle and side roll normal forces against Krause-Hettler; bulk flexure resistance
against pretension and against speed with Hettler's eq. (4) (bulk share, DIN 22101) overlaid
(figs. 9-10); sag ratio against pretension. Every plot names the study variant (full / quick).
"""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def ok_points(table):
    return [p for p in table["points"] if "outputs" in p]


def save(fig, folder, name):
    path = os.path.join(folder, name)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    print(path)


def plot_seed000(table, folder):
    pts = ok_points(table)
    for case in sorted({p["case"] for p in pts}):
        cp = sorted((p for p in pts if p["case"] == case),
                    key=lambda p: p["coordinates"]["rotation_angle_deg"])
        if not cp:
            continue
        angles = [p["coordinates"]["rotation_angle_deg"] for p in cp]
        fig, ax = plt.subplots(figsize=(6.4, 4.2))
        for k in range(6):
            f = [p["outputs"]["middle_panel_normal_N"][k] for p in cp]
            ax.plot(angles, f, marker="o", label=f"roll {k} ({-90 + 60 * k:+d} deg)")
        ax.set_xlabel("pipe rotation angle (overlap from the top), deg")
        ax.set_ylabel("roll normal force, N")
        ax.set_title(f"seed 000, case {case}: middle panel ({table['variant']})")
        ax.set_xticks(range(0, 361, 30))
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7, ncol=2)
        save(fig, folder, f"seed000_{case}_roll_forces.png")


def plot_seed001(table, folder):
    pts = ok_points(table)
    speeds = sorted({p["coordinates"]["belt_speed_m_s"] for p in pts})
    pres = sorted({p["coordinates"]["pretension_N"] for p in pts})

    def series(x_key, group_key, group, y):
        sel = sorted((p for p in pts if p["coordinates"][group_key] == group),
                     key=lambda p: p["coordinates"][x_key])
        return [p["coordinates"][x_key] for p in sel], [y(p) for p in sel]

    o = lambda key: (lambda p: p["outputs"].get(key, float("nan")))  # noqa: E731
    variant = table["variant"]

    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    for F in pres:
        x, y = series("belt_speed_m_s", "pretension_N", F, o("load_ratio"))
        ax.plot(x, y, marker="o", label=f"coupled, Fpre {F / 1e3:g} kN")
    if pts:
        ax.axhline(pts[0]["outputs"].get("krause_hettler_load_ratio", float("nan")), color="k",
                   ls="--", label="Krause-Hettler")
    ax.set_xlabel("belt speed v, m/s")
    ax.set_ylabel("load ratio F_middle / F_side")
    ax.set_title(f"seed 001 fig. 3: load ratio ({variant})")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7)
    save(fig, folder, "seed001_load_ratio.png")

    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    for F in pres:
        x, y = series("belt_speed_m_s", "pretension_N", F, o("middle_normal_over_krause_hettler"))
        ax.plot(x, y, marker="o", label=f"middle roll, Fpre {F / 1e3:g} kN")
        x, y = series("belt_speed_m_s", "pretension_N", F,
                      o("side_inner_bearing_over_krause_hettler"))
        ax.plot(x, y, marker="s", ls=":", label=f"side inner bearing, Fpre {F / 1e3:g} kN")
    ax.axhline(1.0, color="k", lw=0.8)
    ax.axhspan(1.03, 1.11, color="C0", alpha=0.1, label="seed 001: middle +3 ... 11 %")
    ax.axhspan(0.60, 0.75, color="C1", alpha=0.1, label="seed 001: side inner -25 ... 40 %")
    ax.set_xlabel("belt speed v, m/s")
    ax.set_ylabel("coupled / Krause-Hettler")
    ax.set_title(f"seed 001: roll forces against Krause-Hettler ({variant})")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=6, ncol=2)
    save(fig, folder, "seed001_roll_forces_vs_krause_hettler.png")

    for x_key, group_key, groups, xlabel, name, scale in (
            ("pretension_N", "belt_speed_m_s", speeds, "pretension Fpre, kN", "fpre", 1e-3),
            ("belt_speed_m_s", "pretension_N", pres, "belt speed v, m/s", "speed", 1.0)):
        fig, ax = plt.subplots(figsize=(6.4, 4.2))
        for i, g in enumerate(groups):
            lab = f"v {g:g} m/s" if group_key == "belt_speed_m_s" else f"Fpre {g / 1e3:g} kN"
            x, y = series(x_key, group_key, g, o("bulk_flexure_resistance_N"))
            ax.plot([v * scale for v in x], y, marker="o", color=f"C{i}", label="coupled, " + lab)
            x, y = series(x_key, group_key, g, o("hettler_bulk_flexure_N"))
            ax.plot([v * scale for v in x], y, ls="--", color=f"C{i}", label="Hettler eq. (4), " + lab)
        ax.set_xlabel(xlabel)
        ax.set_ylabel("bulk flexure resistance per idler spacing, N")
        ax.set_title(f"seed 001 figs. 9-10 ({variant})")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=6, ncol=2)
        save(fig, folder, f"seed001_flexure_vs_{name}.png")

    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    for v in speeds:
        x, y = series("pretension_N", "belt_speed_m_s", v, o("sag_ratio"))
        ax.plot([a / 1e3 for a in x], y, marker="o", label=f"v {v:g} m/s")
    ax.axhline(0.02, color="k", ls="--", label="sag ratio 0.02 (Hettler's eq. validity)")
    ax.set_xlabel("pretension Fpre, kN")
    ax.set_ylabel("sag ratio z_max / lT")
    ax.set_title(f"seed 001: sag ratio ({variant})")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7)
    save(fig, folder, "seed001_sag_ratio.png")


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    with open(sys.argv[1]) as f:
        table = json.load(f)
    os.makedirs(sys.argv[2], exist_ok=True)
    plotters = {"seed000": plot_seed000, "seed001": plot_seed001}
    if table.get("study") not in plotters:
        sys.exit(f"plot_study.py: no plots for study '{table.get('study')}'")
    plotters[table["study"]](table, sys.argv[2])


if __name__ == "__main__":
    main()
