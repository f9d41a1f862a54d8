#!/usr/bin/env bash
# Accuracy of the DEM step on the trough point (the point of trough_cost.sh: the shipped
# data/scenes/trough.toml, 0.4 s loading, 0.3 s transport, 0.2 s window): the outputs at
# dem.rayleigh_fraction 0.05, 0.1 and 0.2, and at 0.1 with another seed (the window's scatter,
# against which a step's change is judged). The automatic DEM step is min(fraction x dt_R,
# t_contact / 20) (docs/dem.md); the FEM step follows as a whole number of DEM steps.
# Two runs at a time, one thread each, side by side on 2 cores (both see the same machine).
#
# Usage: bench/coupling/dem_step.sh [BINARY] [OUT_DIR]
set -euo pipefail
here="$(cd "$(dirname "$0")/../.." && pwd)"
binary="${1:-$here/build/beltlab}"
out="${2:-$here/bench_out/dem_step}"
mkdir -p "$out"
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs);" \
  "load before: $(cut -d' ' -f1-3 /proc/loadavg); commit $(git -C "$here" rev-parse --short HEAD)"
run() {  # label fraction seed
  local json="$out/$1.json"
  [ -f "$json" ] && return 0
  "$binary" run "$here/data/scenes/trough.toml" --set run.settle_time=0.4 \
    --set run.transport_time=0.3 --set run.measure_time=0.2 --set dem.rayleigh_fraction="$2" \
    --seed "$3" --json "$json" --quiet --threads 1
}
run f0.05 0.05 1 &
run f0.1 0.1 1 &
wait
run f0.2 0.2 1 &
run f0.1_seed2 0.1 2 &
wait
/usr/bin/python3 - "$out" << 'PY'
import json, sys
d = sys.argv[1]
labels = ["f0.05", "f0.1", "f0.1_seed2", "f0.2"]
r = {k: json.load(open(f"{d}/{k}.json")) for k in labels}
print("| run | DEM step, s | fraction of dt_R / t_c | sub-cycles | FEM step, s | wall time, s "
      "| middle roll / KH | side inner bearing / KH | load ratio | sag ratio "
      "| bulk flexure resistance, contact / dissipation (N) | roll reactions | energy balance |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
for k in labels:
    j = r[k]
    print(f"| {k} | {j['dem_dt_s']:.3g} | {j['dt_fraction_rayleigh']:.3f} / {j['dt_fraction_hertz']:.3f} "
          f"| {j['subcycles']} | {j['fem_dt_s']:.3g} | {j['wall_time_s']:.0f} "
          f"| {j['middle_normal_over_krause_hettler']:.4f} | {j['side_inner_bearing_over_krause_hettler']:.4f} "
          f"| {j['load_ratio']:.3f} | {j['sag_ratio']:.5f} "
          f"| {j['bulk_flexure_resistance_N']:.2f} / {j['bulk_flexure_resistance_energy_N']:.2f} "
          f"| {j['roll_reaction_error']:.1e} | {j['energy_balance_error']:.1e} |")
ref = r["f0.05"]
print("\nChange against f0.05:")
for k in labels[1:]:
    j = r[k]
    parts = [f"{q} {100 * (j[q] / ref[q] - 1):+.2f} %" for q in
             ("middle_normal_over_krause_hettler", "side_inner_bearing_over_krause_hettler",
              "load_ratio", "sag_ratio", "bulk_flexure_resistance_N", "bulk_flexure_resistance_energy_N")]
    print(f"- {k}: " + ", ".join(parts))
PY
echo "load after: $(cut -d' ' -f1-3 /proc/loadavg)"
