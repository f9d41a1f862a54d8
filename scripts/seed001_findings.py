#!/usr/bin/env python3
"""The findings of seed 001 (../shared/reference/README.md, "Findings of seed 001 that a full model
should reproduce") set against a `beltlab study seed001` table: one row per finding with the
figures of this study, the plot that shows it, and whether it is reproduced.

Usage: seed001_findings.py STUDY_DIR [OUT.md] [--overwrite]
       seed001_findings.py --self-test   (the rules on two synthetic studies, one made to agree
                                          with every finding, one to contradict every one)
(reads STUDY_DIR/study.json and study.h5; writes OUT.md, default STUDY_DIR/findings.md, and
refuses to replace an existing file without --overwrite). `beltlab study seed001` writes
STUDY_DIR/findings.md itself (through scripts/plot_study.py), with the table it writes.

The verdicts follow stated rules (each in its row), so that they can be argued with: a finding
is "reproduced" when every figure the seed gives holds, "partly" when the trend holds but a
figure does not, "not reproduced" otherwise, "not measured" when the study lacks the points.
"""
import json
import math
import os
import sys


def mean(xs):
    xs = [x for x in xs if x == x]
    return sum(xs) / len(xs) if xs else float("nan")


def fmt(x, digits=3):
    return "-" if x != x else f"{x:.{digits}g}"


def span(xs, digits=3):
    xs = [x for x in xs if x == x]
    return "-" if not xs else f"{fmt(min(xs), digits)} ... {fmt(max(xs), digits)}"


class Study:
    def __init__(self, folder):
        with open(os.path.join(folder, "study.json")) as f:
            self.table = json.load(f)
        if self.table.get("study") != "seed001":
            sys.exit(f"seed001_findings.py: {folder}/study.json is study "
                     f"'{self.table.get('study')}', not seed001")
        self.h5 = os.path.join(folder, "study.h5")
        ok = [p for p in self.table["points"] if "outputs" in p]
        self.trough = {self.key(p): p["outputs"] for p in ok if not p["case"].startswith("slice")}
        self.slice = {self.key(p): p for p in ok if p["case"].startswith("slice")}
        self.speeds = sorted({k[0] for k in self.trough})
        self.pretensions = sorted({k[1] for k in self.trough})

    @staticmethod
    def key(p):
        c = p["coordinates"]
        return (c["belt_speed_m_s"], c["pretension_N"])

    def out(self, v, F, name):
        return self.trough.get((v, F), {}).get(name, float("nan"))

    def all(self, name):
        return [o.get(name, float("nan")) for o in self.trough.values()]

    def slice_out(self, v, F, name):
        p = self.slice.get((v, F))
        return p["outputs"].get(name, float("nan")) if p else float("nan")

    def slice_series(self, v, F):
        """(t_norm, fx) of a slice point from study.h5, or None."""
        p = self.slice.get((v, F))
        if not p or not os.path.exists(self.h5):
            return None
        import h5py

        with h5py.File(self.h5, "r") as f:
            g = f.get(f"points/{p['label']}/time_series/slice")
            if g is None:
                return None
            return list(g["t_norm"][:]), list(g["fx"][:])


def finding_load_ratio(s):
    zeta = s.all("load_ratio")
    kh = mean(s.all("krause_hettler_load_ratio"))
    noise = mean(s.all("load_ratio_std"))
    # Dependence on v (at each Fpre) and on Fpre (at each v): the range across the other
    # coordinate, against twice the window's standard deviation (the noise of one point).
    dv = [max(s.out(v, F, "load_ratio") for v in s.speeds) -
          min(s.out(v, F, "load_ratio") for v in s.speeds) for F in s.pretensions]
    dF = [max(s.out(v, F, "load_ratio") for F in s.pretensions) -
          min(s.out(v, F, "load_ratio") for F in s.pretensions) for v in s.speeds]
    above = all(z > 1.1 * kh for z in zeta if z == z)
    depends = mean(dv) > 2 * noise and mean(dF) > 2 * noise
    verdict = ("reproduced" if above and depends else "partly" if above or depends else
               "not reproduced")
    return ("Load ratio zeta depends on v and Fpre; Krause-Hettler's (independent of both) is much "
            "smaller than the coupled model's",
            f"zeta {span(zeta)} over the points, Krause-Hettler {fmt(kh)}; range over v at fixed "
            f"Fpre {span(dv, 2)}, over Fpre at fixed v {span(dF, 2)}, window std {fmt(noise, 2)}",
            "rule: every zeta > 1.1 x Krause-Hettler, and both ranges above twice the window std",
            "seed001_load_ratio.png", verdict)


def finding_roll_forces(s):
    # The coupled bed weighs less than the DIN section it is inserted into (particles not placed,
    # fallen off): compared with Krause-Hettler at the bed's own load where the study has it
    # (the trough scene's `*_at_bed_load` outputs), else with the section's (then the bed's
    # deficit counts as a difference of the roll forces, and the row says so).
    at_bed = all(o.get("middle_normal_over_krause_hettler_at_bed_load") is not None
                 for o in s.trough.values())
    suffix = "_at_bed_load" if at_bed else ""
    mid = s.all("middle_normal_over_krause_hettler" + suffix)
    inner = s.all("side_inner_bearing_over_krause_hettler" + suffix)
    m_in = sum(1 for x in mid if 1.03 <= x <= 1.11)
    i_in = sum(1 for x in inner if 0.60 <= x <= 0.75)
    n = len(mid)
    mid_trend = all(x > 1 for x in mid)
    inner_trend = all(x < 1 for x in inner)
    verdict = ("reproduced" if m_in == n and i_in == n else
               "partly" if mid_trend or inner_trend else "not reproduced")
    basis = ("Krause-Hettler at the bed's own load" if at_bed else
             "Krause-Hettler for the full DIN section (this study has no `_at_bed_load` outputs; "
             "the bed is lighter than the section, which lowers both ratios)")
    section = ""
    if at_bed:
        section = (f"; against the full section: middle "
                   f"{span(s.all('middle_normal_over_krause_hettler'))}, side inner bearing "
                   f"{span(s.all('side_inner_bearing_over_krause_hettler'))}")
    return ("Middle-roll radial force 3-11 % above Krause-Hettler; side roll's inner bearing "
            "25-40 % below",
            f"{basis}: middle {span(mid)} ({m_in} of {n} points in 1.03-1.11), side inner "
            f"bearing {span(inner)} ({i_in} of {n} in 0.60-0.75){section}",
            "rule: reproduced if every point is in both ranges, partly if the signs hold "
            "(middle above, inner bearing below) at every point",
            "seed001_roll_forces_vs_krause_hettler.png", verdict)


def finding_sag_position(s):
    x = s.out(2.0, 10e3, "sag_position_x_over_lT")
    allx = s.all("sag_position_x_over_lT")
    if x != x:
        return ("Belt deflection not symmetric: maximum sag near 0.56 lT (v = 2 m/s, 10 kN)",
                "point v2_F10 missing", "", "seed001_sag_ratio.png", "not measured")
    # The sag position is read on the deflection's sampling (bench: 0.02 lT or finer); 0.03 lT
    # around 0.56 is the tolerance.
    verdict = ("reproduced" if abs(x - 0.56) <= 0.03 else
               "partly" if x > 0.5 else "not reproduced")
    return ("Belt deflection not symmetric: maximum sag near 0.56 lT (v = 2 m/s, 10 kN)",
            f"maximum at {fmt(x)} lT at v = 2 m/s, 10 kN; {span(allx)} lT over the points",
            "rule: within 0.03 lT of 0.56 (partly: beyond mid-span, > 0.5 lT)",
            "seed001_sag_ratio.png (values in study.json)", verdict)


def finding_slice_shape(s):
    peaks = [p["outputs"].get("fx_peak_t_norm", float("nan")) for p in s.slice.values()]
    if not peaks:
        return ("Slice: Fx near zero until the maximum sag, rising after 0.5 lT, peak at 0.87-0.9 "
                "lT, then a fast drop (possibly negative)", "no slice points", "",
                "seed001_slice_fx_v*.png", "not measured")
    n_in = sum(1 for t in peaks if 0.87 <= t <= 0.90)
    # Shape from the series: the mean abs(Fx) before t_norm 0.5 against the peak, and the lowest
    # Fx after the peak (a drop below zero is the seed's lift-off).
    early, after = [], []
    for (v, F), p in s.slice.items():
        ser = s.slice_series(v, F)
        peak = p["outputs"].get("fx_peak_N", float("nan"))
        if not ser or not peak == peak or peak == 0:
            continue
        t, fx = ser
        tp = p["outputs"].get("fx_peak_t_norm", 1.0)
        e = [abs(f) for tt, f in zip(t, fx) if tt < 0.5]
        a = [f for tt, f in zip(t, fx) if tt > tp]
        if e:
            early.append(mean(e) / peak)
        if a:
            after.append(min(a) / peak)
    near = sum(1 for t in peaks if 0.85 <= t <= 0.95)
    verdict = ("reproduced" if n_in == len(peaks) else
               "partly" if near >= len(peaks) / 2 else "not reproduced")
    return ("Slice: summed x force near zero until the maximum sag, rising after 0.5 lT, peak at "
            "0.87-0.9 lT, then a fast drop, possibly negative",
            f"peak at t_norm {span(peaks)} ({n_in} of {len(peaks)} in 0.87-0.90, {near} in "
            f"0.85-0.95); mean abs(Fx) before 0.5 lT / peak {span(early, 2)}; lowest Fx after the "
            f"peak / peak {span(after, 2)}",
            "rule: every peak in 0.87-0.90 (partly: half of them within 0.85-0.95)",
            "seed001_slice_fx_v*.png", verdict)


def finding_fnorm(s):
    p0 = s.slice_out(1.0, 20e3, "fx_peak_N")
    h0 = s.slice_out(1.0, 20e3, "hettler_bulk_flexure_resistance_N")
    if p0 != p0:
        return ("F_Norm grows strongly, non-linearly as Fpre falls and v rises; can double within "
                "sag ratios below 0.02; near Hettler's eq. (4) at high pretension; at 5 kN the sag "
                "ratio exceeds 0.025", "slice point v1_F20 missing", "",
                "seed001_fnorm_vs_*.png", "not measured")
    fn = {k: s.slice_out(*k, "fx_peak_N") / p0 for k in s.slice}
    hn = {k: s.slice_out(*k, "hettler_bulk_flexure_resistance_N") / h0 for k in s.slice}
    low_F = min(s.pretensions)
    high_F = max(s.pretensions)
    # Grows as Fpre falls (at every v) and as v rises (at every Fpre): F_Norm at the lowest
    # pretension over that at the highest, and at the highest speed over the lowest.
    by_F = [fn.get((v, low_F), float("nan")) / fn.get((v, high_F), float("nan")) for v in s.speeds]
    by_v = [fn.get((max(s.speeds), F), float("nan")) / fn.get((min(s.speeds), F), float("nan"))
            for F in s.pretensions]
    doubled_low_sag = [k for k, f in fn.items()
                       if f >= 2 and s.out(*k, "sag_ratio") < 0.02]
    sag5 = [s.out(v, low_F, "sag_ratio") for v in s.speeds]
    near_hettler = [fn[(v, high_F)] / hn[(v, high_F)] for v in s.speeds if (v, high_F) in fn]
    grows = all(x > 1 for x in by_F if x == x) and all(x > 1 for x in by_v if x == x)
    sag_ok = all(x > 0.025 for x in sag5 if x == x)
    near_ok = all(0.8 <= x <= 1.25 for x in near_hettler)
    score = sum([grows, bool(doubled_low_sag), sag_ok, near_ok])
    verdict = "reproduced" if score == 4 else "partly" if score >= 2 else "not reproduced"
    return ("F_Norm (Fx peak over the v = 1 m/s, 20 kN point's) grows strongly and non-linearly "
            "as Fpre falls and v rises; can double within sag ratios below 0.02; close to "
            "Hettler's eq. (4) at high pretension; at 5 kN the sag ratio exceeds 0.025",
            f"F_Norm {span(list(fn.values()))}; at {low_F / 1e3:g} kN over {high_F / 1e3:g} kN "
            f"{span(by_F, 2)} (per v), at {max(s.speeds):g} over {min(s.speeds):g} m/s "
            f"{span(by_v, 2)} (per Fpre); points with F_Norm >= 2 below sag ratio 0.02: "
            f"{len(doubled_low_sag)}; sag ratio at {low_F / 1e3:g} kN {span(sag5)}; at "
            f"{high_F / 1e3:g} kN F_Norm / Hettler's normalised {span(near_hettler, 2)}",
            "rule: four checks (grows both ways at every point; a doubling below sag 0.02; sag "
            "ratio > 0.025 at 5 kN at every v; F_Norm within 0.8-1.25 of Hettler's at 20 kN): "
            "all four reproduced, two or three partly",
            "seed001_fnorm_vs_fpre.png, seed001_fnorm_vs_speed.png", verdict)


def finding_mustoe(s):
    # Mustoe and Bin: normalised sag 1, 2, 3 -> normalised power 1, 2.45, 3.92. Here per belt
    # speed: the sag ratio and the bulk flexure resistance (dissipation) of each pretension over
    # the 20 kN point's, and Mustoe's curve interpolated at that normalised sag.
    curve = [(1.0, 1.0), (2.0, 2.45), (3.0, 3.92)]

    def mustoe(r):
        if r < 1 or r > 3:
            return float("nan")
        for (a, pa), (b, pb) in zip(curve, curve[1:]):
            if a <= r <= b:
                return pa + (pb - pa) * (r - a) / (b - a)
        return float("nan")

    high_F = max(s.pretensions)
    rows, dev = [], []
    for v in s.speeds:
        s0 = s.out(v, high_F, "sag_ratio")
        u0 = s.out(v, high_F, "bulk_flexure_resistance_energy_N")
        for F in s.pretensions:
            if F == high_F:
                continue
            rs = s.out(v, F, "sag_ratio") / s0
            ru = s.out(v, F, "bulk_flexure_resistance_energy_N") / u0
            m = mustoe(rs)
            rows.append(f"v {v:g}, {F / 1e3:g} kN: sag x{fmt(rs, 2)}, resistance x{fmt(ru, 2)}"
                        f" (Mustoe {fmt(m, 2)})")
            if m == m:
                dev.append(ru / m)
    verdict = ("not measured" if not dev else "reproduced" if all(0.75 <= d <= 1.33 for d in dev)
               else "partly" if all(d > 1 / 3 for d in dev) and mean(dev) > 0.5 else
               "not reproduced")
    return ("Mustoe and Bin: normalised sag 1, 2, 3 gave normalised power 1, 2.45, 3.92",
            "; ".join(rows[:6]) + ("; ..." if len(rows) > 6 else "") +
            f"; resistance over Mustoe's at the same normalised sag {span(dev, 2)}",
            "rule: within a factor 4/3 of Mustoe's curve wherever the normalised sag is in 1-3 "
            "(bulk flexure resistance from the dissipation over the window)",
            "values in study.json", verdict)


def write(folder, out):
    """Writes the findings table of the study in folder to out (atomically)."""
    s = Study(folder)
    rows = [f(s) for f in (finding_load_ratio, finding_roll_forces, finding_sag_position,
                           finding_slice_shape, finding_fnorm, finding_mustoe)]
    t = s.table
    lines = [f"# Seed 001 findings against `{t.get('command_line', 'beltlab study seed001')}`",
             "",
             f"Variant: {t.get('variant')}; {len(s.trough)} trough and {len(s.slice)} slice "
             f"points; study wall time {fmt(t.get('wall_time_s', float('nan')), 4)} s. Trough "
             "points run the shipped trough.toml's phases (not the seed's 13.5 s): see "
             "docs/studies.md.", "",
             "| seed 001 finding | this study | rule | plot | verdict |",
             "|---|---|---|---|---|"]
    for finding, figures, rule, plot, verdict in rows:
        lines.append(f"| {finding} | {figures} | {rule} | {plot} | **{verdict}** |")
    tmp = out + ".tmp"
    with open(tmp, "w") as f:
        f.write("\n".join(lines) + "\n")
    os.replace(tmp, out)


def make_synthetic_study(folder, agrees):
    """A seed001 table (and study.h5 with the slices' series) made to agree with every finding
    (agrees=True) or to contradict every one."""
    import h5py

    curve = {1.0: 1.0, 2.0: 2.45, 4.0 / 3.0: 1.0 + 1.45 / 3.0}  # Mustoe at the sags below
    points = []
    for v in (1.0, 2.0, 4.0, 6.0):
        for F in (5e3, 10e3, 15e3, 20e3):
            if agrees:
                o = dict(load_ratio=2.0 + 0.1 * v + 2e3 / F * 5, load_ratio_std=0.02,
                         krause_hettler_load_ratio=1.65, middle_normal_over_krause_hettler=1.05,
                         side_inner_bearing_over_krause_hettler=0.68, sag_ratio=130.0 / F,
                         sag_position_x_over_lT=0.56 if (v, F) == (2.0, 10e3) else 0.55,
                         bulk_flexure_resistance_energy_N=5.0 * curve.get(20e3 / F, 5.0))
                peak, hettler, t_peak = 8.0 * (20e3 / F) ** 1.2 * (1 + 0.2 * v), 12.0 * (
                    0.9 + 0.1 * v) * (20e3 / F) ** 0.8, 0.88
            else:
                o = dict(load_ratio=1.65, load_ratio_std=0.02, krause_hettler_load_ratio=1.65,
                         middle_normal_over_krause_hettler=0.95,
                         side_inner_bearing_over_krause_hettler=1.05, sag_ratio=50.0 / F,
                         sag_position_x_over_lT=0.45,
                         bulk_flexure_resistance_energy_N=1.0 * curve.get(20e3 / F, 1.0) * (
                             0.2 if F < 20e3 else 1.0))
                peak, hettler, t_peak = 8.0 * (F / 20e3), 12.0, 0.5
            c = dict(belt_speed_m_s=v, pretension_N=F)
            label = f"v{v:g}_F{F / 1e3:g}"
            points.append(dict(label=label, case=f"Fpre {F / 1e3:g} kN", coordinates=c,
                               outputs=o))
            points.append(dict(label="slice_" + label, case=f"slice Fpre {F / 1e3:g} kN",
                               coordinates=c, outputs=dict(
                                   fx_peak_N=peak, fx_peak_t_norm=t_peak,
                                   hettler_bulk_flexure_resistance_N=hettler)))
    os.makedirs(folder, exist_ok=True)
    with open(os.path.join(folder, "study.json"), "w") as f:
        json.dump(dict(study="seed001", variant="synthetic", command_line="self-test",
                       wall_time_s=0.0, points=points), f)
    with h5py.File(os.path.join(folder, "study.h5"), "w") as f:
        for p in points:
            if p["case"].startswith("slice"):
                g = f.create_group(f"points/{p['label']}/time_series/slice")
                t = [i / 100 for i in range(101)]
                o = p["outputs"]
                g["t_norm"] = t
                g["fx"] = [o["fx_peak_N"] * math.exp(-((x - o["fx_peak_t_norm"]) / 0.08) ** 2)
                           for x in t]


def self_test():
    import tempfile

    failures = 0
    with tempfile.TemporaryDirectory() as tmp:
        for agrees, expected in ((True, "reproduced"), (False, "not reproduced")):
            folder = os.path.join(tmp, "agrees" if agrees else "contradicts")
            make_synthetic_study(folder, agrees)
            s = Study(folder)
            for f in (finding_load_ratio, finding_roll_forces, finding_sag_position,
                      finding_slice_shape, finding_fnorm, finding_mustoe):
                verdict = f(s)[4]
                ok = verdict == expected
                failures += not ok
                print(f"{'ok  ' if ok else 'FAIL'} {f.__name__}: {verdict} (expected {expected})")
            write(folder, os.path.join(folder, "findings.md"))
    sys.exit(1 if failures else 0)


def main():
    if sys.argv[1:] == ["--self-test"]:
        self_test()
    args = [a for a in sys.argv[1:] if a != "--overwrite"]
    if len(args) not in (1, 2):
        sys.exit(__doc__)
    folder = args[0]
    out = args[1] if len(args) == 2 else os.path.join(folder, "findings.md")
    if os.path.exists(out) and "--overwrite" not in sys.argv:
        sys.exit(f"seed001_findings.py: {out} exists (--overwrite replaces it)")
    write(folder, out)
    print(f"seed001_findings.py: wrote {out}")


if __name__ == "__main__":
    main()
