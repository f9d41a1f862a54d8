#!/usr/bin/env python3
"""Markdown tables of a seed000 study (beltlab study seed000): per case, the points' run times,
the roll reactions against belt + bulk weight, the static coupling's bed support error and
windows, the fill reached and the overlap's least distance; then the six roll forces of the
middle panel at the chosen angles.

Usage: scripts/seed000_table.py STUDY_JSON [--angles 0 90 180]
"""
import argparse
import json
import math
import sys


def span(values, fmt):
    values = [v for v in values if v is not None and not math.isnan(v)]
    if not values:
        return "-"
    lo, hi = min(values), max(values)
    return fmt.format(lo) if lo == hi else f"{fmt.format(lo)} ... {fmt.format(hi)}"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("study_json")
    ap.add_argument("--angles", type=int, nargs="+", default=[0, 90, 180])
    args = ap.parse_args()
    with open(args.study_json) as f:
        study = json.load(f)
    if study.get("study") != "seed000":
        sys.exit(f"{args.study_json}: study '{study.get('study')}', expected seed000")
    points = study["points"]
    print(f"Total wall time {study['wall_time_s']:.0f} s "
          f"(sum of the points' run times {study['point_run_time_sum_s']:.0f} s).\n")
    print("| case | points | run time per point | roll reactions / (belt + bulk) - 1 "
          "| bed support error | windows | fill reached | overlap least distance, m |")
    print("|---|---|---|---|---|---|---|---|")
    cases = []
    for p in points:
        if p["case"] not in cases:
            cases.append(p["case"])
    for case in cases:
        pts = [p for p in points if p["case"] == case]
        out = [p["outputs"] for p in pts]
        get = lambda key: [o.get(key) for o in out]
        print(f"| {case} | {len(pts)} | {span([p['wall_time_s'] for p in pts], '{:.1f}')} s "
              f"| {span(get('roll_reaction_error'), '{:+.1e}')} "
              f"| {span(get('static_bed_support_error'), '{:+.1e}')} "
              f"| {span(get('static_bed_windows'), '{:.0f}')} "
              f"| {span(get('fill_achieved'), '{:.3f}')} "
              f"| {span(get('overlap_min_distance_m'), '{:.4f}')} |")
    print("\n| point | roll 0 | roll 1 | roll 2 | roll 3 | roll 4 | roll 5 | sum |")
    print("|---|---|---|---|---|---|---|---|")
    for case in cases:
        for angle in args.angles:
            label = f"{case}_a{angle:03d}"
            match = [p for p in points if p["label"] == label]
            if not match:
                continue
            o = match[0]["outputs"]
            forces = o["middle_panel_normal_N"]
            cells = " | ".join(f"{v:.1f}" for v in forces)
            print(f"| {label} | {cells} | {o['middle_panel_normal_sum_N']:.1f} |")
    warned = [p["label"] for p in points if p["warnings"]]
    if warned:
        print(f"\nPoints with warnings: {', '.join(warned)}.")


if __name__ == "__main__":
    main()
