#!/usr/bin/env bash
# Newton iterations and wall time of the shipped static scenes with and without the Newton
# increment limit (solver.max_increment = 0: none; 0.05 m: the default), and the key result of
# each, to show the limit changes the path, not the answer (bench/RESULTS.md, FEM).
# Usage: bench/fem/newton_increment_limit.sh [BUILD_DIR] [OUT_DIR] [THREADS]
set -euo pipefail
here="$(cd "$(dirname "$0")/../.." && pwd)"
build="${1:-$here/build}"
out="${2:-$here/bench_out/newton_increment_limit}"
threads="${3:-2}"
mkdir -p "$out"
echo "machine: $(nproc) cores; load before: $(cut -d' ' -f1-3 /proc/loadavg); commit $(git -C "$here" rev-parse --short HEAD)"
echo "| case | limit (m) | Newton iterations | wall (s) | sag_max_m | middle_panel_normal_sum_N |"
echo "|---|---|---|---|---|---|"
run() {
  local name="$1"
  shift
  for inc in 0 0.05; do
    local json="$out/$name-$inc.json"
    [ -f "$json" ] || "$build/beltlab" run "$@" --set solver.max_increment=$inc --json "$json" \
      --quiet --threads "$threads" > "$out/$name-$inc.log" 2>&1 || true
    /usr/bin/python3 - "$name" "$inc" "$json" "$out/$name-$inc.log" <<'PY'
import json, sys
name, inc, path, log = sys.argv[1:5]
try:
    r = json.load(open(path))
except OSError:
    print(f"| {name} | {inc} | failed: {open(log).read()[-200:]} | | | |")
    sys.exit(0)
print(f"| {name} | {inc} | {r['newton_iterations']} | {r['wall_time_s']:.1f} | "
      f"{r.get('sag_max_m', '')} | {r.get('middle_panel_normal_sum_N', '')} |")
PY
  done
}
S="$here/data/scenes"
for v in 1 2 4 6; do run "trough_empty_v$v" "$S/trough_empty.toml" --set belt.speed=$v; done
run trough_empty_v4_20kN "$S/trough_empty.toml" --set belt.speed=4 --set trough.pretension=20000
run pipe_empty "$S/pipe_empty.toml"
run belt_span "$S/belt_span.toml"
echo "load after: $(cut -d' ' -f1-3 /proc/loadavg)"
