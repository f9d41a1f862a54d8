#!/usr/bin/env bash
# The reduced model's prediction of whole designs (bench/RESULTS.md, "rom: whole-design
# prediction speed"): one design and a batch, on one thread, for the shipped ROM; the analytic
# baselines alone are the reference in the same run. Builds the benchmark first.
#   bench/rom/rom_predict.sh [BUILD_DIR] [ROM.h5] [extra rom_predict_bench options]
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
build="${1:-$root/build}"
rom="${2:-$root/data/rom/hettler_trough.rom.h5}"
shift 2 || shift $# || true
source "$root/bench/rom/bench_common.sh"
build_bench "$build" rom_predict_bench
print_machine "$root"
cmd=("$build/bench/rom/rom_predict_bench" "$rom" "$@")
echo "\$ ${cmd[*]#$root/}"
"${cmd[@]}"
