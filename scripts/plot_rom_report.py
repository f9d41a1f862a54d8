#!/usr/bin/env python3
"""Plots a `beltlab report` JSON (docs/rom.md) to a PNG.

    plot_rom_report.py REPORT.json OUT.png

error-vs-time: relative error against wall time per evaluation, log-log, one panel per output,
one marker per model level; learning-curve: held-out error against the number of full-model
runs, space-filling (solid) and adaptive (dashed); multi-fidelity: held-out error against the
budget, fine-only and co-kriging.
"""
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def panels(n):
    cols = min(3, n)
    rows = (n + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(4.2 * cols, 3.4 * rows), squeeze=False)
    return fig, [a for row in axes for a in row]


def error_vs_time(r, out):
    levels = r["levels"]
    names = [k for k in levels[0]["outputs"]]
    fig, axes = panels(len(names))
    markers = "os^Dv<>p*h"
    for ax, name in zip(axes, names):
        for i, lv in enumerate(levels):
            o = lv["outputs"].get(name, {})
            e = o.get("rms_relative_error", o.get("rms_relative_std_error"))
            if e is None or e <= 0:
                continue
            ax.loglog(lv["wall_time_per_evaluation_s"], e, markers[i % len(markers)],
                      label=lv["level"])
        ax.set_title(name, fontsize=9)
        ax.set_xlabel("wall time per evaluation (s)")
        ax.set_ylabel("RMS relative error")
        ax.grid(True, which="both", alpha=0.3)
    axes[0].legend(fontsize=7)
    for ax in axes[len(names):]:
        ax.axis("off")
    fig.suptitle(f"error against run time, {r['designs']} held-out designs, reference {r['reference']}")
    fig.tight_layout()
    fig.savefig(out, dpi=120)


def learning_curve(r, out):
    sf, ad = r["space_filling"], r["adaptive"]
    pts = sf or ad
    names = list(pts[0]["outputs"]) if pts else []
    fig, axes = panels(max(1, len(names)))
    for ax, name in zip(axes, names):
        for series, style, label in ((sf, "-o", "space-filling (Sobol')"),
                                     (ad, "--s", f"adaptive from {r['adaptive_base']}")):
            xs = [p["runs"] for p in series if name in p["outputs"]]
            ys = [p["outputs"][name]["heldout_rms_relative_error"] for p in series
                  if name in p["outputs"]]
            if xs:
                ax.semilogy(xs, ys, style, label=label)
        ax.set_title(name, fontsize=9)
        ax.set_xlabel("full-model runs")
        ax.set_ylabel("held-out RMS relative error")
        ax.grid(True, which="both", alpha=0.3)
    if names:
        axes[0].legend(fontsize=7)
    for ax in axes[len(names):]:
        ax.axis("off")
    fig.tight_layout()
    fig.savefig(out, dpi=120)


def multi_fidelity(r, out):
    rows = r["budgets"]
    names = sorted({k for b in rows for k in b["multi_fidelity"]})
    fig, axes = panels(max(1, len(names)))
    for ax, name in zip(axes, names):
        xs = [b["budget_s"] for b in rows if name in b["multi_fidelity"]]
        fo = [b["fine_only"][name]["heldout_rms_relative_error"] for b in rows
              if name in b["multi_fidelity"] and name in b["fine_only"]]
        mf = [b["multi_fidelity"][name]["rms_relative_error"] for b in rows
              if name in b["multi_fidelity"]]
        if len(fo) == len(xs):
            ax.loglog(xs, fo, "-o", label="fine only")
        ax.loglog(xs, mf, "--s", label="co-kriging: half the time fine, half coarse")
        ax.set_title(name, fontsize=9)
        ax.set_xlabel("total run time (s)")
        ax.set_ylabel("fine held-out RMS relative error")
        ax.grid(True, which="both", alpha=0.3)
    if names:
        axes[0].legend(fontsize=7)
    for ax in axes[len(names):]:
        ax.axis("off")
    fig.tight_layout()
    fig.savefig(out, dpi=120)


def main():
    with open(sys.argv[1]) as f:
        j = json.load(f)
    kind = j.get("report")
    if kind == "error-vs-time":
        error_vs_time(j["error_vs_time"], sys.argv[2])
    elif kind == "learning-curve":
        learning_curve(j["learning_curve"], sys.argv[2])
    elif kind == "multi-fidelity":
        multi_fidelity(j["multi_fidelity"], sys.argv[2])
    else:
        sys.exit(f"plot_rom_report.py: unknown report kind {kind!r}")


if __name__ == "__main__":
    main()
