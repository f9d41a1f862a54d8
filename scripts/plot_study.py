#!/usr/bin/env python3
"""Plots of a `beltlab study` table (study.json) as PNG files in an output folder.

    /usr/bin/python3 scripts/plot_study.py study_seed000/study.json study_seed000/plots

seed000: the six roll forces of the middle panel against the pipe rotation angle, one plot per
case (seed 000). seed001: load ratio against belt speed with the Krause-Hettler value (seed 001
fig. 3); middle and side roll normal forces against Krause-Hettler; bulk flexure resistance
against pretension and against speed with Hettler's eq. (4) (bulk share, DIN 22101) overlaid
(figs. 9-10); sag ratio against pretension; and findings.md beside study.json (the seed's
findings against the study, scripts/seed001_findings.py). Every plot names the study variant
(full / quick).
A study file's study (the table has "axes", docs/studies.md): one plot per scalar output against
the first swept key, one line per value of the second (if any; with more swept keys, one line
per combination of the keys after the first); replicates are drawn as dots, the line through
their mean.
"""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from plot_common import save  # noqa: E402


def ok_points(table):
    return [p for p in table["points"] if "outputs" in p]


def finish(fig, ax, folder, name, xlabel, ylabel, title, **legend):
    """Labels, title, grid and a legend (matplotlib's legend arguments, none: no legend) on ax,
    then fig as folder/name."""
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.grid(True, alpha=0.3)
    if legend:
        ax.legend(**legend)
    save(fig, folder, name)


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
        ax.set_xticks(range(0, 361, 30))
        finish(fig, ax, folder, f"seed000_{case}_roll_forces.png",
               "pipe rotation angle (overlap from the top), deg", "roll normal force, N",
               f"seed 000, case {case}: middle panel ({table['variant']})", fontsize=7, ncol=2)


def plot_seed001(table, folder, h5_file):
    allpts = ok_points(table)
    pts = [p for p in allpts if not p["case"].startswith("slice")]
    slices = [p for p in allpts if p["case"].startswith("slice")]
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
    finish(fig, ax, folder, "seed001_load_ratio.png", "belt speed v, m/s",
           "load ratio F_middle / F_side", f"seed 001 fig. 3: load ratio ({variant})", fontsize=7)

    # Against Krause-Hettler at the bed's own load where the study has it (the bed weighs less
    # than the DIN section; scripts/seed001_findings.py), else at the section's.
    at_bed = bool(pts) and all("middle_normal_over_krause_hettler_at_bed_load" in p["outputs"]
                               for p in pts)
    sfx = "_at_bed_load" if at_bed else ""
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    for F in pres:
        x, y = series("belt_speed_m_s", "pretension_N", F,
                      o("middle_normal_over_krause_hettler" + sfx))
        ax.plot(x, y, marker="o", label=f"middle roll, Fpre {F / 1e3:g} kN")
        x, y = series("belt_speed_m_s", "pretension_N", F,
                      o("side_inner_bearing_over_krause_hettler" + sfx))
        ax.plot(x, y, marker="s", ls=":", label=f"side inner bearing, Fpre {F / 1e3:g} kN")
    ax.axhline(1.0, color="k", lw=0.8)
    ax.axhspan(1.03, 1.11, color="C0", alpha=0.1, label="seed 001: middle +3 ... 11 %")
    ax.axhspan(0.60, 0.75, color="C1", alpha=0.1, label="seed 001: side inner -25 ... 40 %")
    finish(fig, ax, folder, "seed001_roll_forces_vs_krause_hettler.png", "belt speed v, m/s",
           "coupled / Krause-Hettler" + (" at the bed's load" if at_bed else " (full DIN section)"),
           f"seed 001: roll forces against Krause-Hettler ({variant})", fontsize=6, ncol=2)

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
        finish(fig, ax, folder, f"seed001_flexure_vs_{name}.png", xlabel,
               "bulk flexure resistance per idler spacing, N", f"seed 001 figs. 9-10 ({variant})",
               fontsize=6, ncol=2)

    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    for v in speeds:
        x, y = series("pretension_N", "belt_speed_m_s", v, o("sag_ratio"))
        ax.plot([a / 1e3 for a in x], y, marker="o", label=f"v {v:g} m/s")
    ax.axhline(0.02, color="k", ls="--", label="sag ratio 0.02 (Hettler's eq. validity)")
    finish(fig, ax, folder, "seed001_sag_ratio.png", "pretension Fpre, kN", "sag ratio z_max / lT",
           f"seed 001: sag ratio ({variant})", fontsize=7)
    if slices:
        plot_seed001_slices(table, slices, folder, h5_file)


def plot_seed001_slices(table, slices, folder, h5_file):
    """Figs. 5-8: Fx(t_norm) per belt speed, lines per pretension (from study.h5); figs. 9-10:
    F_Norm, the Fx peak normalised by the v = 1 m/s, Fpre = 20 kN point, against Fpre and v,
    with Hettler's eq. (4) normalised the same way."""
    import h5py

    variant = table["variant"]
    c = lambda p, k: p["coordinates"][k]  # noqa: E731
    speeds = sorted({c(p, "belt_speed_m_s") for p in slices})
    pres = sorted({c(p, "pretension_N") for p in slices})
    with h5py.File(h5_file, "r") as f:
        for v in speeds:
            fig, ax = plt.subplots(figsize=(6.4, 4.2))
            for F in pres:
                sel = [p for p in slices if c(p, "belt_speed_m_s") == v and c(p, "pretension_N") == F]
                if not sel:
                    continue
                g = f[f"points/{sel[0]['label']}/time_series/slice"]
                ax.plot(g["t_norm"][:], g["fx"][:], label=f"Fpre {F / 1e3:g} kN")
            ax.axhline(0, color="k", lw=0.8)
            ax.axvspan(0.87, 0.90, color="C3", alpha=0.15, label="seed 001: peak at 0.87-0.9")
            finish(fig, ax, folder, f"seed001_slice_fx_v{v:g}.png", "t_norm = position / lT",
                   "summed x contact force on the belt Fx, N",
                   f"seed 001 figs. 5-8: slice at v = {v:g} m/s ({variant})", fontsize=7)
    ref = [p for p in slices if c(p, "belt_speed_m_s") == 1.0 and c(p, "pretension_N") == 20e3]
    if not ref:
        return
    peak0 = ref[0]["outputs"]["fx_peak_N"]
    h0 = ref[0]["outputs"].get("hettler_bulk_flexure_resistance_N", float("nan"))
    for x_key, g_key, groups, xlabel, name, scale in (
            ("pretension_N", "belt_speed_m_s", speeds, "pretension Fpre, kN", "fpre", 1e-3),
            ("belt_speed_m_s", "pretension_N", pres, "belt speed v, m/s", "speed", 1.0)):
        fig, ax = plt.subplots(figsize=(6.4, 4.2))
        for i, gv in enumerate(groups):
            sel = sorted((p for p in slices if c(p, g_key) == gv), key=lambda p: c(p, x_key))
            x = [c(p, x_key) * scale for p in sel]
            lab = f"v {gv:g} m/s" if g_key == "belt_speed_m_s" else f"Fpre {gv / 1e3:g} kN"
            ax.plot(x, [p["outputs"]["fx_peak_N"] / peak0 for p in sel], marker="o",
                    color=f"C{i}", label="slice, " + lab)
            ax.plot(x, [p["outputs"].get("hettler_bulk_flexure_resistance_N", float("nan")) / h0
                        for p in sel], ls="--", color=f"C{i}", label="Hettler eq. (4), " + lab)
        finish(fig, ax, folder, f"seed001_fnorm_vs_{name}.png", xlabel,
               "F_Norm (peak / peak at v = 1 m/s, Fpre = 20 kN)",
               f"seed 001 figs. 9-10: F_Norm ({variant})", fontsize=6, ncol=2)


def plot_file_study(table, folder):
    pts = ok_points(table)
    axes = table["axes"]
    x_axis, line_axes = axes[0], axes[1:]
    outputs = sorted({k for p in pts for k, v in p["outputs"].items()
                      if isinstance(v, (int, float)) and not isinstance(v, bool)})

    def unit_text(axis):
        return f", {axis['unit']}" if axis["unit"] not in ("", "-") else ""

    def line_of(p):
        return tuple(p["coordinates"][a["key"]] for a in line_axes)

    lines = sorted({line_of(p) for p in pts})
    for out in outputs:
        fig, ax = plt.subplots(figsize=(6.4, 4.2))
        for i, line in enumerate(lines):
            sel = [p for p in pts if line_of(p) == line and out in p["outputs"]]
            if not sel:
                continue
            xs = sorted({p["coordinates"][x_axis["key"]] for p in sel})
            # Replicates: every run as a dot, the line through their mean at each x.
            by_x = {x: [p["outputs"][out] for p in sel if p["coordinates"][x_axis["key"]] == x]
                    for x in xs}
            label = ", ".join(f"{a['key']} = {v:g}{unit_text(a)[1:]}"
                              for a, v in zip(line_axes, line)) or None
            ax.plot(xs, [sum(v) / len(v) for v in by_x.values()], marker="o", color=f"C{i % 10}",
                    label=label)
            if any(len(v) > 1 for v in by_x.values()):
                ax.plot([x for x in xs for _ in by_x[x]], [y for x in xs for y in by_x[x]],
                        ls="none", marker=".", color=f"C{i % 10}", alpha=0.5)
        finish(fig, ax, folder, f"{table['study']}_{out}.png", x_axis["key"] + unit_text(x_axis),
               out, f"{table['study']}: {out}", **({"fontsize": 7} if line_axes else {}))


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    with open(sys.argv[1]) as f:
        table = json.load(f)
    os.makedirs(sys.argv[2], exist_ok=True)
    h5_file = os.path.join(os.path.dirname(os.path.abspath(sys.argv[1])), "study.h5")
    if "axes" in table:
        plot_file_study(table, sys.argv[2])
    elif table.get("study") == "seed000":
        plot_seed000(table, sys.argv[2])
    elif table.get("study") == "seed001":
        plot_seed001(table, sys.argv[2], h5_file)
        # The seed's findings against this study, beside study.json (refreshed with it).
        import seed001_findings

        folder = os.path.dirname(os.path.abspath(sys.argv[1]))
        seed001_findings.write(folder, os.path.join(folder, "findings.md"))
    else:
        sys.exit(f"plot_study.py: no plots for study '{table.get('study')}'")


if __name__ == "__main__":
    main()
