#!/usr/bin/env python3
"""CalculiX comparison of the belt span (an independent FEM code on the same strip).

The same strip (length l, width b, thickness t, isotropic E, nu), simply supported along both ends
(w = 0 at x = 0 and x = l, long edges free), under uniform pressure p, solved by CalculiX (S8R
shells, linear static) and by beltlab (isogeometric Kirchhoff-Love, via the hidden Catch2 case
"bench: simply supported isotropic strip ..."). Prints both mid-span deflections (centre line and
edge) and their difference. Goal: within 3 %.

Usage: bench/fem/calculix_span.py [--build build] [--ne 32]
Installs calculix-ccx with apt-get if ccx is missing.
"""
import argparse, os, re, shutil, subprocess, sys, tempfile

P = dict(l=1.0, b=0.8, t=0.01, E=2e8, nu=0.3, p=0.01)


def ensure_ccx():
    if shutil.which("ccx"):
        return
    subprocess.run(["apt-get", "update"], check=True)
    subprocess.run(["apt-get", "install", "-y", "calculix-ccx"], check=True)


def ccx_deflection(nx, ny, workdir):
    l, b = P["l"], P["b"]
    gx, gy = 2 * nx + 1, 2 * ny + 1
    nid = {}
    lines = ["*NODE"]
    for j in range(gy):
        for i in range(gx):
            if i % 2 == 1 and j % 2 == 1:
                continue  # S8R: no centre node
            n = len(nid) + 1
            nid[(i, j)] = n
            lines.append(f"{n}, {l * i / (gx - 1):.10g}, {b * j / (gy - 1) - 0.5 * b:.10g}, 0")
    lines.append("*ELEMENT, TYPE=S8R, ELSET=EALL")
    e = 0
    for ey in range(ny):
        for ex in range(nx):
            i, j = 2 * ex, 2 * ey
            c = [nid[(i, j)], nid[(i + 2, j)], nid[(i + 2, j + 2)], nid[(i, j + 2)],
                 nid[(i + 1, j)], nid[(i + 2, j + 1)], nid[(i + 1, j + 2)], nid[(i, j + 1)]]
            e += 1
            lines.append(f"{e}, " + ", ".join(map(str, c)))
    ends0 = [n for (i, j), n in nid.items() if i == 0]
    ends1 = [n for (i, j), n in nid.items() if i == gx - 1]
    mid = nid[(nx, ny)] if (nx, ny) in nid else None
    edge = nid[(nx, 0)]
    lines += ["*NSET, NSET=END0"] + [str(n) for n in ends0]
    lines += ["*NSET, NSET=END1"] + [str(n) for n in ends1]
    lines += ["*NSET, NSET=NMID", str(mid), str(edge)]
    lines += ["*BOUNDARY", "END0, 3, 3", "END1, 3, 3", "END0, 1, 1", f"{nid[(0, ny)]}, 2, 2",
              "*MATERIAL, NAME=BELT", "*ELASTIC", f"{P['E']}, {P['nu']}",
              "*SHELL SECTION, ELSET=EALL, MATERIAL=BELT", f"{P['t']}",
              "*STEP", "*STATIC", "*DLOAD", f"EALL, P, {P['p']}",
              "*NODE PRINT, NSET=NMID", "U", "*END STEP"]
    inp = os.path.join(workdir, "span.inp")
    with open(inp, "w") as f:
        f.write("\n".join(lines) + "\n")
    subprocess.run(["ccx", "span"], cwd=workdir, check=True, stdout=subprocess.DEVNULL)
    disp = {}
    with open(os.path.join(workdir, "span.dat")) as f:
        for line in f:
            m = re.match(r"\s*(\d+)\s+(\S+)\s+(\S+)\s+(\S+)", line)
            if m and int(m.group(1)) in (mid, edge):
                disp[int(m.group(1))] = abs(float(m.group(4)))
    return disp[mid], disp[edge]


def beltlab_deflection(build, ne):
    env = dict(os.environ, CCX_L=str(P["l"]), CCX_B=str(P["b"]), CCX_T=str(P["t"]),
               CCX_E=str(P["E"]), CCX_NU=str(P["nu"]), CCX_P=str(P["p"]), CCX_NE=str(ne))
    out = subprocess.run([os.path.join(build, "bench", "fem", "fem_bench"), "strip"],
                         env=env, check=True, capture_output=True, text=True).stdout
    w = dict(re.findall(r"beltlab_deflection eta=(\S+) w=(\S+)", out))
    vals = sorted(((float(k), float(v)) for k, v in w.items()), reverse=True)
    return vals[0][1], vals[1][1]  # centre (eta = b/2), edge (eta = 0)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", default="build")
    ap.add_argument("--ne", type=int, default=32, help="beltlab elements along the span")
    ap.add_argument("--ccx-nx", type=int, default=40)
    ap.add_argument("--ccx-ny", type=int, default=32)
    a = ap.parse_args()
    ensure_ccx()
    with tempfile.TemporaryDirectory() as d:
        cc, ce = ccx_deflection(a.ccx_nx, a.ccx_ny, d)
    bc, be = beltlab_deflection(a.build, a.ne)
    D = P["E"] * P["t"] ** 3 / (12 * (1 - P["nu"] ** 2))
    beam = 5 * P["p"] * P["l"] ** 4 / (384 * D)
    print(f"strip l={P['l']} m, b={P['b']} m, t={P['t']} m, E={P['E']:.3g} Pa, nu={P['nu']}, p={P['p']} Pa")
    print(f"plate-strip estimate 5 p l^4/(384 D) = {beam:.6e} m")
    print(f"{'point':8s} {'CalculiX S8R':>14s} {'beltlab':>14s} {'difference':>11s}")
    for name, c, b in (("centre", cc, bc), ("edge", ce, be)):
        print(f"{name:8s} {c:14.6e} {b:14.6e} {100 * (b - c) / c:10.3f} %")
    ok = abs(bc - cc) / cc < 0.03 and abs(be - ce) / ce < 0.03
    print("goal (within 3 %):", "met" if ok else "NOT met")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
