#!/usr/bin/python3
"""Plot the target surfaces of a `beltlab calibrate` report with the solution.

    /usr/bin/python3 scripts/plot_calibration.py REPORT.json [OUT.png]

One panel per target: the target's surrogate over the first two free parameters (the others at
the solution), the measured value as a level line with its +-1 sigma band, the DEM runs (dots,
coloured by their value), the solution (star) and, where the targets do not pin every parameter,
the trade-off curve (white line, solid where it meets every target within uncertainty).
"""
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def features(basis, x, active=None):
    """x: (n, p) normalised; the surrogate's terms in the order calibration/surrogate.hpp uses,
    over the target's active parameters."""
    if active is not None:
        x = x[:, [i for i, a in enumerate(active) if a]]
    n, p = x.shape
    cols = [np.ones(n)] + [x[:, i] for i in range(p)]
    if basis != "linear":
        cols += [x[:, i] ** 2 for i in range(p)]
    if basis == "quadratic":
        cols += [x[:, i] * x[:, j] for i in range(p) for j in range(i + 1, p)]
    return np.stack(cols, axis=1)


def main():
    if len(sys.argv) < 2:
        print(__doc__)
        return 2
    rep = json.load(open(sys.argv[1]))
    out = sys.argv[2] if len(sys.argv) > 2 else sys.argv[1].rsplit(".", 1)[0] + ".png"
    s = rep["surrogates"]
    names, lo, hi = s["parameters"], np.array(s["lower"]), np.array(s["upper"])
    p = len(names)
    sol = np.array([rep[n]["value"] for n in names])
    xs = (sol - lo) / (hi - lo)
    targets = list(rep["targets"].keys())
    fig, axes = plt.subplots(1, len(targets), figsize=(5.5 * len(targets), 4.6), squeeze=False)
    trade = rep.get("trade_off")
    for ax, t in zip(axes[0], targets):
        model = s["targets"][t]
        c = np.array(model["coefficients"])
        y, u = rep["targets"][t]["value"], rep["targets"][t]["uncertainty"]
        runs = [r for r in rep["runs"] if r["target"] == t]
        if p == 1:
            g = np.linspace(0, 1, 200)[:, None]
            ax.plot(lo[0] + g[:, 0] * (hi[0] - lo[0]), features(model["basis"], g, model.get("active")) @ c, "k-",
                    label="surrogate")
            ax.axhspan(y - u, y + u, color="tab:orange", alpha=0.3, label="target +- 1 sigma")
            ax.plot([r[names[0]] for r in runs], [r["value"] for r in runs], "o", ms=4,
                    label="DEM runs")
            ax.axvline(sol[0], color="tab:red", label="solution")
            ax.set_xlabel(names[0])
            ax.set_ylabel(rep["targets"][t]["result"])
            ax.legend(fontsize=8)
            ax.set_title(t)
            continue
        a, b = 0, 1
        ga, gb = np.meshgrid(np.linspace(0, 1, 120), np.linspace(0, 1, 120))
        X = np.tile(xs, (ga.size, 1))
        X[:, a], X[:, b] = ga.ravel(), gb.ravel()
        Z = (features(model["basis"], X, model.get("active")) @ c).reshape(ga.shape)
        A = lo[a] + ga * (hi[a] - lo[a])
        B = lo[b] + gb * (hi[b] - lo[b])
        cf = ax.contourf(A, B, Z, levels=20, cmap="viridis")
        fig.colorbar(cf, ax=ax, label=rep["targets"][t]["result"])
        if Z.min() <= y + u and Z.max() >= y - u:  # the target level lies on this slice
            ax.contour(A, B, Z, levels=[y], colors="tab:red", linewidths=2)
            ax.contour(A, B, Z, levels=[y - u, y + u], colors="tab:red", linestyles="--",
                       linewidths=1)
        else:
            ax.text(0.02, 0.02, f"target {y:g} outside this slice ({Z.min():.1f} ... {Z.max():.1f})",
                    transform=ax.transAxes, color="w", fontsize=8)
        ax.scatter([r[names[a]] for r in runs], [r[names[b]] for r in runs],
                   c=[r["value"] for r in runs], cmap="viridis", vmin=Z.min(), vmax=Z.max(),
                   edgecolors="k", s=28, zorder=3)
        if trade:
            pts = trade["points"]
            ax.plot([q[names[a]] for q in pts], [q[names[b]] for q in pts], "w:", lw=1)
            w = [q for q in pts if q["within_uncertainty"]]
            if w:
                ax.plot([q[names[a]] for q in w], [q[names[b]] for q in w], "w-", lw=2,
                        label="trade-off (within uncertainty)")
                ax.legend(fontsize=8, loc="upper right")
        ax.plot(sol[a], sol[b], "r*", ms=16, mec="k", zorder=4)
        others = ", ".join(f"{names[k]} = {sol[k]:.3g}" for k in range(p) if k not in (a, b))
        ax.set_title(f"{t}: target {y:g} +- {u:g}" + (f"\n({others})" if others else ""))
        ax.set_xlabel(names[a])
        ax.set_ylabel(names[b])
    fig.suptitle(f"beltlab calibrate: {rep['status']}, {rep['dem_runs']} DEM runs "
                 f"({rep.get('dem_wall_time_s', rep['wall_time_s']):.0f} s of DEM)")
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    print(out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
