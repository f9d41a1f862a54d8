#!/usr/bin/env bash
# Angle of repose from beltlab and LIGGGHTS 3.8 on the same lifting-cylinder test
# (data/scenes/repose.toml: 3000 beads of 4 mm, 50 mm tube, 0.05 m/s lift), both heaps fitted by
# the same code (`beltlab fit-repose`). Goal: within 1.5 deg. Same law (hertz, history, epsd2,
# LIGGGHTS's viscoelastic damping), same dt and skin, fixed phase durations in both codes.
# Both at the beads' 5 MPa of in.repose (the shipped file's beads have 10 MPa since 2026-12-24).
set -euo pipefail
cd "$(dirname "$0")/.."
BELTLAB=${BELTLAB:-build/beltlab}
WORK=bench/work/repose
mkdir -p "$WORK"
command -v liggghts > /dev/null || bash scripts/install_packages.sh --bench
DT=2.4e-5; SKIN=0.0008; N=3000; RC=0.025; HC=0.1; V=0.05; D=0.004
FILL=0.4; HEAP=1.0
fill_steps=$(/usr/bin/python3 -c "print(round($FILL/$DT))")
lift_steps=$(/usr/bin/python3 -c "print(round($HC/$V/$DT))")
heap_steps=$(/usr/bin/python3 -c "print(round($HEAP/$DT))")
# the same insertion column as beltlab's repose scene (solid fraction 0.2)
fill_top=$(/usr/bin/python3 -c "import math; r=$RC-0.05*$D*0.1; print(max($HC, $N*math.pi/6*$D**3/(0.2*math.pi*r*r)))")
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), $(date -u +%F)"
# Open tube of 96 facets as ASCII STL.
/usr/bin/python3 - "$WORK/tube.stl" $RC $HC <<'PY'
import math, sys
path, r, h = sys.argv[1], float(sys.argv[2]), float(sys.argv[3])
n = 96
with open(path, "w") as f:
    f.write("solid tube\n")
    for k in range(n):
        a0, a1 = 2*math.pi*k/n, 2*math.pi*(k+1)/n
        p = [(r*math.cos(a0), r*math.sin(a0), 0), (r*math.cos(a1), r*math.sin(a1), 0),
             (r*math.cos(a1), r*math.sin(a1), h), (r*math.cos(a0), r*math.sin(a0), h)]
        am = 0.5*(a0+a1)
        for tri in ((p[0], p[1], p[2]), (p[0], p[2], p[3])):
            f.write(f"facet normal {-math.cos(am)} {-math.sin(am)} 0\n outer loop\n")
            for v in tri: f.write(f"  vertex {v[0]} {v[1]} {v[2]}\n")
            f.write(" endloop\nendfacet\n")
    f.write("endsolid tube\n")
PY
cp bench/liggghts/in.repose "$WORK/"
# REUSE_LIGGGHTS=1 keeps an existing LIGGGHTS heap (bench/work/repose/heap.dump).
if [[ "${REUSE_LIGGGHTS:-0}" != 1 || ! -f "$WORK/heap.dump" ]]; then
( cd "$WORK" && /usr/bin/time -f "LIGGGHTS wall %e s" liggghts -in in.repose -log log.repose \
    -var dt $DT -var skin $SKIN -var radius $(/usr/bin/python3 -c "print($D/2)") \
    -var fill_radius $(/usr/bin/python3 -c "print($RC-0.05*$D*0.1)") -var fill_top $fill_top \
    -var n $N -var fill_steps $fill_steps -var lift_speed $V -var lift_steps $lift_steps \
    -var heap_steps $heap_steps > liggghts.out )
fi
/usr/bin/time -f "beltlab wall %e s" $BELTLAB run data/scenes/repose.toml --threads 1 --quiet \
  --overwrite --out "$WORK/beltlab_heap.h5" --json "$WORK/beltlab_heap.json" \
  --set dem.dt=$DT --set dem.skin=$SKIN --set dem.contact.damping=viscoelastic \
  --set materials.grit.youngs_modulus=5.0e6 \
  --set repose.rest_speed=1e-9 --set repose.settle_time=$FILL --set repose.heap_settle_time=$HEAP
echo "--- beltlab heap, fitted by beltlab fit-repose"
$BELTLAB fit-repose "$WORK/beltlab_heap.h5" --max-z $HC | tee "$WORK/fit_beltlab.txt"
echo "--- LIGGGHTS heap, fitted by beltlab fit-repose"
$BELTLAB fit-repose "$WORK/heap.dump" --max-z $HC | tee "$WORK/fit_liggghts.txt"
/usr/bin/python3 - "$WORK" <<'PY'
import sys
w = sys.argv[1]
def angle(f):
    d = dict(l.split() for l in open(f))
    return float(d["angle_of_repose_deg"]), float(d["angle_of_repose_std_error_deg"])
(a, ea), (b, eb) = angle(w + "/fit_beltlab.txt"), angle(w + "/fit_liggghts.txt")
print("beltlab %.2f +- %.2f deg, LIGGGHTS %.2f +- %.2f deg, difference %.2f deg (goal <= 1.5)" % (a, ea, b, eb, a - b))
PY
