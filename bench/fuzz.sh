#!/usr/bin/env bash
# Fuzzes the scene reader and the results-file reader with libFuzzer for a fixed time each and
# reports executions and crashes.   bench/fuzz.sh [SECONDS_PER_TARGET]   (default 120)
set -euo pipefail
cd "$(dirname "$0")/.."
secs=${1:-120}
command -v clang++ > /dev/null || apt-get install -y -qq clang libclang-rt-14-dev libomp-14-dev
cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang \
  -DCMAKE_CXX_COMPILER=clang++ -DBELTLAB_FUZZ=ON -DBELTLAB_NATIVE=OFF > build-fuzz.log 2>&1
cmake --build build-fuzz -j "$(nproc)" --target fuzz_scene_reader fuzz_results_reader >> build-fuzz.log 2>&1
mkdir -p bench/work/fuzz/scene_corpus bench/work/fuzz/results_corpus
cp data/scenes/*.toml bench/work/fuzz/scene_corpus/
echo "machine: $(nproc) cores, $(date -u +%F); $secs s per target"
for t in scene_reader results_reader; do
  corpus=bench/work/fuzz/${t%_reader}_corpus
  [[ $t == results_reader ]] && corpus=bench/work/fuzz/results_corpus
  log=bench/work/fuzz/$t.log
  set +e
  ./build-fuzz/fuzz/fuzz_$t "$corpus" -max_total_time="$secs" -max_len=4096 \
    -artifact_prefix=bench/work/fuzz/$t- > "$log" 2>&1
  rc=$?
  set -e
  execs=$(grep -o "stat::number_of_executed_units: [0-9]*" "$log" | awk '{print $2}')
  [[ -z "$execs" ]] && execs=$(grep -Eo "#[0-9]+" "$log" | tail -1 | tr -d '#')
  crashes=$(ls bench/work/fuzz/$t-crash-* 2>/dev/null | wc -l)
  echo "fuzz_$t: exit $rc, $execs executions, $crashes crashes"
done
