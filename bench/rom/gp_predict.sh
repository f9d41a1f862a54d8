#!/usr/bin/env bash
# GP prediction speed (bench/RESULTS.md, "rom: GP prediction speed"): one point and batches for
# N = 150 training runs in D = 7 inputs, one thread, both kernels. Builds the benchmark first.
#   bench/rom/gp_predict.sh [BUILD_DIR] [extra gp_predict_bench options]
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
build="${1:-$root/build}"
shift || true
source "$root/bench/rom/bench_common.sh"
build_bench "$build" gp_predict_bench
print_machine "$root"
for kernel in matern52 squared_exponential; do
  cmd=("$build/bench/rom/gp_predict_bench" --runs 150 --inputs 7 --kernel "$kernel" "$@")
  echo "\$ ${cmd[*]#$root/}"
  "${cmd[@]}"
  echo
done
