#!/bin/sh
# The shear cell's steady friction against cell size and shear rate (docs/scenes.md "shear_cell"):
# the verification case bench/scenes/shear_cell_spheres.toml (500 beads of 3.6/4.4 mm, contact
# friction 0.5, 500 Pa, inertial number 0.01, cell 6 x 6 mean diameters, about 9 high) against
# a wider cell, a taller layer, half and twice the shear rate, and a second seed; each a pre-shear
# to a strain of 2 whose second half is averaged. Prints one row per case: the steady friction
# coefficient with its batch-means standard error, the measured inertial number and the solid
# fraction. One core, one run after the other (about 1 min of CPU for the lot).
#   bench/shear_cell_size_rate.sh [build/beltlab] [OUTDIR] [FRICTION]
set -eu
here=$(cd "$(dirname "$0")" && pwd)
beltlab=${1:-$here/../build/beltlab}
out=${2:-/tmp/beltlab_shear_cell_bench}
friction=${3:-0.5}
scene=$here/scenes/shear_cell_spheres.toml
mkdir -p "$out"

run() {  # name, then --set overrides
  name=$1
  shift
  "$beltlab" run "$scene" --set "pairs.0.friction=$friction" "$@" --threads 1 --quiet \
    --overwrite --json "$out/$name.json"
}

run base
run seed2 --seed 2
run wide --set shear_cell.cell_size=0.036 --set shear_cell.particles=1125
run tall --set shear_cell.particles=1000
run slow --set shear_cell.inertial_number=0.005
run fast --set shear_cell.inertial_number=0.02

/usr/bin/python3 - "$out" <<'EOF'
import json, sys
out = sys.argv[1]
rows = [("base", "6 x 6 d, 500 beads, I = 0.01"), ("seed2", "base, seed 2"),
        ("wide", "9 x 9 d, 1125 beads"), ("tall", "6 x 6 d, 1000 beads (twice the height)"),
        ("slow", "base, I = 0.005"), ("fast", "base, I = 0.02")]
print("| case | set-up | mu (steady) | std error | I | solid fraction | wall s |")
print("|---|---|---|---|---|---|---|")
for name, what in rows:
    d = json.load(open("%s/%s.json" % (out, name)))
    print("| %s | %s | %.4f | %.4f | %.4f | %.4f | %.1f |" % (
        name, what, d["steady_friction_coefficient"], d["steady_friction_coefficient_std_error"],
        d["inertial_number"], d["solid_fraction"], d["wall_time_s"]))
EOF
