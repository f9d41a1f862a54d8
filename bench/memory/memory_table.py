#!/usr/bin/env python3
"""Tables of bench/memory/memory_and_stations.sh from its output folder (Markdown on stdout).

Per scene: peak resident memory (/usr/bin/time -v), particles, belt dofs, and the memory above
the process's floor (the impact scene's peak: binary, libraries, HDF5, OpenMP) per particle and
per dof. Per number of stations: the coupled and the empty trough's costs and their growth,
the exponent b of cost ~ length^b between the shortest and the longest belt (length in spans,
stations - 1: the belt section is periodic over (stations - 1) lT).
"""
import json
import math
import os
import sys

DEM = ["impact", "packing", "bulk_density", "repose", "wall_friction", "shear_cell"]
BELT = ["belt_span", "trough_empty", "pipe_empty"]
COUPLED = ["trough", "pipe", "slice"]


def load(folder, name):
    j, t = os.path.join(folder, name + ".json"), os.path.join(folder, name + ".time")
    if not (os.path.exists(j) and os.path.exists(t)):
        return None
    with open(j) as f:
        d = json.load(f)
    with open(t) as f:
        peak_kb, wall, user, sys_ = (float(v) for v in f.read().split()[:4])
    return {
        "peak_B": peak_kb * 1024.0,
        "wall_s": wall,
        "cpu_s": user + sys_,
        "particles": int(d.get("particles", 0) or 0),
        "dofs": int(d.get("dofs", 0) or 0),
        "steps": int(d.get("steps", 0) or 0),
        "share_dem": d.get("time_share_dem"),
        "share_fem": d.get("time_share_fem"),
        "share_transfer": d.get("time_share_transfer"),
    }


def mib(b):
    return b / 2**20


def scenes_table(folder):
    floor = load(folder, "impact")
    if floor is None:
        return
    base = floor["peak_B"]
    print(f"Process floor (impact scene, 3 spheres): {mib(base):.1f} MiB\n")
    print("| scene | particles | belt dofs | peak memory | above the floor | per particle | per dof |")
    print("|---|---|---|---|---|---|---|")
    per_particle = []
    rows = []
    for name in DEM + BELT + COUPLED:
        r = load(folder, name)
        if r is None:
            continue
        above = max(r["peak_B"] - base, 0.0)
        pp = pd = "-"
        if name in DEM and r["particles"] > 3:
            pp = above / r["particles"]
            per_particle.append(pp)
            pp = f"{pp:.0f} B"
        elif name in BELT and r["dofs"] > 0:
            pd = f"{above / r['dofs']:.0f} B"
        rows.append((name, r, above, pp, pd))
    # The coupled scenes' belt share: what is left after their particles at the largest DEM
    # scene's figure per particle (the small cells carry more fixed overhead per particle).
    dem_pp = None
    for name in ("packing", "bulk_density"):
        r = load(folder, name)
        if r and r["particles"] > 0:
            dem_pp = max(r["peak_B"] - base, 0.0) / r["particles"]
            break
    for name, r, above, pp, pd in rows:
        if name in COUPLED and r["dofs"] == 0 and r["particles"] > 0:
            pp = f"{above / r['particles']:.0f} B"  # DEM over a stored belt: no dofs of its own
        elif name in COUPLED and dem_pp is not None:
            if r["particles"] > 0:
                pp = f"({dem_pp:.0f} B)"
            if r["dofs"] > 0:
                pd = f"{max(above - dem_pp * r['particles'], 0.0) / r['dofs']:.0f} B"
        print(f"| {name} | {r['particles']} | {r['dofs']} | {mib(r['peak_B']):.1f} MiB | "
              f"{mib(above):.1f} MiB | {pp} | {pd} |")
    print()


def slope(n, y):
    return math.log(y[-1] / y[0]) / math.log(n[-1] / n[0]) if y[0] > 0 and y[-1] > 0 else float("nan")


def stations_table(folder):
    for kind in ("trough", "trough_empty"):
        rows = []
        for n in (2, 4, 8):
            r = load(folder, f"stations_{kind}_{n}")
            if r is not None:
                rows.append((n, r))
        if len(rows) < 2:
            continue
        print(f"`{kind}` against its number of stations (belt length (stations - 1) lT):\n")
        print("| stations | particles | dofs | peak memory | per dof | wall | CPU | CPU per dof-step "
              "| DEM / FEM / transfer |")
        print("|---|---|---|---|---|---|---|---|---|")
        for n, r in rows:
            shares = "-"
            if r["share_dem"] is not None:
                shares = (f"{100 * r['share_dem']:.0f} / {100 * r['share_fem']:.0f} / "
                          f"{100 * r['share_transfer']:.0f} %")
            print(f"| {n} | {r['particles']} | {r['dofs']} | {mib(r['peak_B']):.1f} MiB | "
                  f"{r['peak_B'] / max(r['dofs'], 1) / 1024:.1f} kB | {r['wall_s']:.1f} s | "
                  f"{r['cpu_s']:.1f} s | {1e6 * r['cpu_s'] / max(r['dofs'], 1) / max(r['steps'], 1):.2f} us "
                  f"| {shares} |")
        spans = [n - 1 for n, _ in rows]
        print()
        print(f"growth exponent b (cost ~ length^b, {spans[0]} to {spans[-1]} spans): "
              f"dofs {slope(spans, [max(r['dofs'], 1) for _, r in rows]):.2f}"
              + (f", particles {slope(spans, [r['particles'] for _, r in rows]):.2f}"
                 if rows[0][1]["particles"] > 0 else "")
              + f", peak memory {slope(spans, [r['peak_B'] for _, r in rows]):.2f}, "
              f"wall {slope(spans, [r['wall_s'] for _, r in rows]):.2f}, "
              f"CPU {slope(spans, [r['cpu_s'] for _, r in rows]):.2f}")
        print()


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: memory_table.py OUT_DIR")
    scenes_table(sys.argv[1])
    stations_table(sys.argv[1])


if __name__ == "__main__":
    main()
