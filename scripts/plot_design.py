#!/usr/bin/env python3
"""Plots of a `beltlab design` report (design.json) as PNG files in a folder.

    /usr/bin/python3 scripts/plot_design.py out/design/design.json out/design/plots

pareto.png: the least main resistance per metre at each number of idler stations per 100 m (the
epsilon-constraint sweep of the report's "pareto"), its parts stacked under it, its Pareto-optimal
points filled, the optimum and the base design marked. breakdown.png: the main resistance's parts of the base design, the
optimum on the model and, where the full-model check ran, the optimum on the full model's values.
"""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

PARTS = [("bulk_flexure_N_per_m", "bulk flexure"), ("belt_flexure_N_per_m", "belt flexure"),
         ("indentation_N_per_m", "indentation"), ("idler_rotating_N_per_m", "idler rotating")]


def save(fig, folder, name):
    path = os.path.join(folder, name)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    print(path)


def plot_pareto(report, folder):
    pts = [p for p in report["pareto"]["points"] if p["feasible"]]
    if not pts:
        return
    pts.sort(key=lambda p: p["stations_per_100m"])
    x = [p["stations_per_100m"] for p in pts]
    fig, ax = plt.subplots(figsize=(8.0, 4.4))
    bottom = [0.0] * len(pts)
    for key, label in PARTS:
        top = [b + p["parts"][key] for b, p in zip(bottom, pts)]
        ax.fill_between(x, bottom, top, alpha=0.35, label=label)
        bottom = top
    ax.plot(x, [p["main_resistance_N_per_m"] for p in pts], "k-", label="least main resistance")
    front = [p for p in pts if p["pareto_optimal"]]
    ax.plot([p["stations_per_100m"] for p in front], [p["main_resistance_N_per_m"] for p in front],
            "ko", label="Pareto-optimal")
    ax.plot([p["stations_per_100m"] for p in pts if not p["pareto_optimal"]],
            [p["main_resistance_N_per_m"] for p in pts if not p["pareto_optimal"]], "ko",
            mfc="none", label="dominated")
    if report.get("feasible"):
        o = report
        ax.plot([o["x"]["stations_per_100m"]], [o["breakdown"]["total_N_per_m"]], "r*",
                markersize=14, label="optimum (" + o["objective"]["kind"] + ")")
    b = report["base_design"]
    ax.plot([b["x"]["stations_per_100m"]], [b["breakdown"]["total_N_per_m"]], "bs",
            label="base design")
    ax.set_xlabel("idler stations per 100 m")
    ax.set_ylabel("main resistance per metre, N/m")
    ax.set_title(report["title"], fontsize=9)
    ax.set_ylim(bottom=0)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    save(fig, folder, "pareto.png")


def plot_breakdown(report, folder):
    columns = [("base design", report["base_design"]["breakdown"])]
    if report.get("feasible"):
        columns.append(("optimum (model)", report["breakdown"]))
        check = report.get("full_model_check", {})
        if check.get("ran"):
            columns.append(("optimum (full model)", check["full_model_design"]["breakdown"]))
    fig, ax = plt.subplots(figsize=(8.0, 4.4))
    bottom = [0.0] * len(columns)
    for key, label in PARTS:
        h = [c[key] for _, c in columns]
        ax.bar(range(len(columns)), h, bottom=bottom, label=label)
        bottom = [b + v for b, v in zip(bottom, h)]
    din = [c["din22101_carrying_side_N_per_m"] for _, c in columns]
    ax.plot(range(len(columns)), din, "k_", markersize=40, mew=2,
            label="DIN 22101 (f = 0.02, carrying side)")
    ax.set_xticks(range(len(columns)))
    ax.set_xticklabels([n for n, _ in columns])
    ax.set_ylabel("main resistance per metre, N/m")
    ax.set_title(report["title"], fontsize=9)
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    ax.grid(True, axis="y", alpha=0.3)
    save(fig, folder, "breakdown.png")


def main():
    if len(sys.argv) != 3:
        print(__doc__)
        sys.exit(2)
    with open(sys.argv[1]) as f:
        report = json.load(f)
    os.makedirs(sys.argv[2], exist_ok=True)
    plot_pareto(report, sys.argv[2])
    plot_breakdown(report, sys.argv[2])


if __name__ == "__main__":
    main()
