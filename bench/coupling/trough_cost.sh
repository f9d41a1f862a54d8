#!/usr/bin/env bash
# Cost of one full-fidelity trough point (the goal: a full seed-001 run, 13.5 s
# simulated, under 30 min on 2 cores), measured side by side against a reference binary on the
# same machine in the same invocation, and projected to 13.5 s.
#
# The point is the fidelity benchmark's fine trough (bench/coupling/fidelity.sh): the shipped
# data/scenes/trough.toml (Hettler's rig, 15-20 mm grit, 50 mm elements, v = 2 m/s, 10 kN) with
# 0.4 s loading and 0.3 s transport, the last 0.2 s of it the window: 0.7 s simulated. The
# projection to the seed's 13.5 s scales the wall time by 13.5 / 0.7. Measured on a 3.0 s run
# (0.6 s loading, 2.4 s transport), the transport costs about 15 % more per simulated second than
# the loading, so the projection is a slight underestimate (bench/RESULTS.md).
#
# The loading and the transport phase can be set (seconds simulated): SETTLE=0.6 TRANSPORT=1.2
# MEASURE=0.3 measures a point that is mostly transport, the phase that dominates the 13.5 s run.
#
# Usage: [SETTLE=s] [TRANSPORT=s] [MEASURE=s] bench/coupling/trough_cost.sh REFERENCE_BINARY
#        [BINARY] [OUT_DIR] [THREADS]
set -euo pipefail
here="$(cd "$(dirname "$0")/../.." && pwd)"
reference="${1:?reference beltlab binary (e.g. a build of the commit before the change)}"
binary="${2:-$here/build/beltlab}"
out="${3:-$here/bench_out/trough_cost}"
threads="${4:-2}"
settle="${SETTLE:-0.4}"
transport="${TRANSPORT:-0.3}"
measure="${MEASURE:-0.2}"
mkdir -p "$out"
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs);" \
  "load before: $(cut -d' ' -f1-3 /proc/loadavg); commit $(git -C "$here" rev-parse --short HEAD)"
run() {  # label binary
  local json="$out/$1.json"
  rm -f "$json"
  "$2" run "$here/data/scenes/trough.toml" --set run.settle_time="$settle" \
    --set run.transport_time="$transport" --set run.measure_time="$measure" --json "$json" \
    --quiet --threads "$threads"
}
echo "point: $settle s loading, $transport s transport ($measure s window), $threads threads"
run reference "$reference"
run current "$binary"
/usr/bin/python3 - "$out" "$settle" "$transport" << 'PY'
import json, sys
d = sys.argv[1]
simulated = float(sys.argv[2]) + float(sys.argv[3])
rows = [("wall_time_s", "wall time, s"), ("particles", "particles"), ("steps", "DEM steps"),
        ("subcycles", "sub-cycles"), ("fem_dt_s", "FEM step, s"),
        ("neighbour_rebuilds", "neighbour rebuilds"), ("wall_list_rebuilds", "wall list rebuilds alone"), ("newton_iterations", "Newton iterations"),
        ("time_share_dem", "share DEM"), ("time_share_fem", "share FEM"),
        ("particles_fallen_off", "particles fallen off"),
        ("middle_normal_over_krause_hettler", "middle roll / Krause-Hettler"),
        ("roll_reaction_error", "roll reaction error"), ("energy_balance_error", "energy balance error"),
        ("code_version", "code version")]
r = {k: json.load(open(f"{d}/{k}.json")) for k in ("reference", "current")}
print("| quantity | reference | current |\n|---|---|---|")
for key, label in rows:
    print(f"| {label} | {r['reference'].get(key)} | {r['current'].get(key)} |")
for k in ("reference", "current"):
    t = r[k]["wall_time_s"]
    print(f"{k}: {t:.0f} s for {simulated:g} s simulated; "
          f"projected 13.5 s run: {t / simulated * 13.5 / 60:.1f} min")
PY
