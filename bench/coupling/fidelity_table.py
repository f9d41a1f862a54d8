#!/usr/bin/env python3
"""Tables of bench/coupling/fidelity.sh: each output at the fine fidelity, and its change at the
medium and coarse ones relative to the fine, with the cost of each run.
Usage: fidelity_table.py OUT_DIR"""
import json
import os
import sys

LEVELS = ["fine", "medium", "coarse"]


def roll_means(r):
    """Mean normal force of the centre rolls and of the side rolls over the stations, N."""
    mid = [f["normal_N"] for f in r["roll_forces"] if f["name"].endswith("_centre")]
    side = [f["normal_N"] for f in r["roll_forces"] if not f["name"].endswith("_centre")]
    return sum(mid) / len(mid), sum(side) / len(side)


def trough_outputs(r):
    mid, side = roll_means(r)
    return {
        "middle roll normal force (N)": mid,
        "side roll normal force (N)": side,
        "load_ratio": r["load_ratio"],
        "sag_max_m": r["sag_max_m"],
        "sag_position_x_over_lT": r["sag_position_x_over_lT"],
        "bulk_flexure_resistance_N (contact forces)": r["bulk_flexure_resistance_N"],
        "bulk_flexure_resistance_energy_N (dissipation)": r["bulk_flexure_resistance_energy_N"],
        "roll_reaction_error": r["roll_reaction_error"],
        "energy_balance_error": r["energy_balance_error"],
    }


def trough_cost(r):
    return {
        "particles": r["particles"],
        "DEM step (s)": r["dem_dt_s"],
        "FEM step (s), criterion": f'{r["fem_dt_s"]:.3g}, {r.get("fem_dt_criterion", "")}',
        "sub-cycles": r["subcycles"],
        "belt dofs": r["dofs"],
        "share of time FEM / DEM / transfer": f'{r["time_share_fem"]:.2f} / '
        f'{r["time_share_dem"]:.2f} / {r["time_share_transfer"]:.3f}',
        "wall time (s)": r["wall_time_s"],
    }


def slice_outputs(r):
    return {
        "fx_peak_N": r["fx_peak_N"],
        "fx_peak_t_norm": r["fx_peak_t_norm"],
        "fx_mean_N": r["fx_mean_N"],
        "bulk_flexure_resistance_N (contact forces)": r["bulk_flexure_resistance_N"],
        "bulk_flexure_resistance_energy_N (dissipation)": r["bulk_flexure_resistance_energy_N"],
        "impulse_balance_error": r["impulse_balance_error"],
    }


def slice_cost(r):
    return {
        "particles": r["particles"],
        "DEM step (s)": r["dt_s"],
        "steps": r["steps"],
        "wall time (s)": r["wall_time_s"],
    }


def fmt(v):
    if isinstance(v, str):
        return v
    if isinstance(v, int):
        return str(v)
    return f"{v:.4g}"


def table(out, scene, outputs, cost):
    runs = {}
    for lv in LEVELS:
        path = os.path.join(out, f"{scene}_{lv}.json")
        if os.path.exists(path):
            with open(path) as f:
                runs[lv] = json.load(f)
    if "fine" not in runs:
        print(f"\n{scene}: no fine run in {out} yet ({', '.join(runs) or 'none'} present)")
        return
    levels = [lv for lv in LEVELS if lv in runs]
    print(f"\n### {scene}: outputs, change against the fine run\n")
    print("| output | fine | " + " | ".join(f"{lv}: change" for lv in levels[1:]) + " |")
    print("|---" * len(levels) + "|---|")
    fine = outputs(runs["fine"])
    for key, v in fine.items():
        cells = [fmt(v)]
        for lv in levels[1:]:
            w = outputs(runs[lv])[key]
            rel = (w - v) / abs(v) if v != 0 else float("nan")
            cells.append(f"{fmt(w)} ({rel:+.1%})")
        print(f"| {key} | " + " | ".join(cells) + " |")
    print(f"\n### {scene}: cost\n")
    print("| | " + " | ".join(levels) + " |")
    print("|---" * (len(levels) + 1) + "|")
    costs = {lv: cost(runs[lv]) for lv in levels}
    for key in costs["fine"]:
        print(f"| {key} | " + " | ".join(fmt(costs[lv][key]) for lv in levels) + " |")


def main():
    out = sys.argv[1]
    table(out, "trough", trough_outputs, trough_cost)
    table(out, "slice", slice_outputs, slice_cost)


if __name__ == "__main__":
    main()
