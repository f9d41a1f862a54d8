#!/usr/bin/env bash
# Fuzzes the scene reader, the run and results-file readers and the calibration's runs-file
# reader with libFuzzer for a fixed time each and
# reports executions and crashes.   bench/fuzz.sh [SECONDS_PER_TARGET]   (default 120)
set -euo pipefail
cd "$(dirname "$0")/.."
secs=${1:-120}
stamp=$(date -u +%Y%m%dT%H%M%S)
command -v clang++ > /dev/null || apt-get install -y -qq clang libclang-rt-14-dev libomp-14-dev
cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang \
  -DCMAKE_CXX_COMPILER=clang++ -DBELTLAB_FUZZ=ON -DBELTLAB_NATIVE=OFF > build-fuzz.log 2>&1
cmake --build build-fuzz -j "$(nproc)" --target fuzz_scene_reader fuzz_run_reader fuzz_results_reader \
  fuzz_runs_file \
  >> build-fuzz.log 2>&1
mkdir -p bench/work/fuzz/scene_corpus bench/work/fuzz/results_corpus bench/work/fuzz/run2_corpus \
  bench/work/fuzz/runs_file_corpus
cp data/scenes/*.toml bench/work/fuzz/scene_corpus/
# Seeds for the results reader: the smallest beltlab results file it accepts (the two datasets it
# reads; h5py, latest file format, about 2 kB) and a LIGGGHTS dump. From random bytes alone the
# fuzzer would hardly ever get past the HDF5 superblock.
/usr/bin/python3 - bench/work/fuzz/results_corpus << 'PY'
import sys, h5py, numpy as np
d = sys.argv[1]
with h5py.File(d + "/seed.h5", "w", libver="latest") as f:
    f["fields/final/particles/position"] = np.array([[0, 0, 0.002], [0.004, 0, 0.002]], float)
    f["fields/final/particles/radius"] = np.array([0.002, 0.002], float)
open(d + "/seed.dump", "w").write("ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n2\n"
    "ITEM: BOX BOUNDS pp pp ff\n-1 1\n-1 1\n0 1\nITEM: ATOMS id x y z radius\n"
    "1 0 0 0.002 0.002\n2 0.004 0 0.002 0.002\n")
PY
# Seed for the runs-file reader: a calibration runs file of two runs over two parameters, in the
# layout of docs/calibration.md "Restart" (fixed-length strings, as beltlab writes them).
/usr/bin/python3 - bench/work/fuzz/runs_file_corpus << 'PY'
import sys, h5py, numpy as np
with h5py.File(sys.argv[1] + "/seed.h5", "w", libver="latest") as f:
    f["parameter_names"] = np.array([b"mu_r", b"mu_w"], dtype="S4")
    f["target"] = np.array([b"wall", b"wall"], dtype="S4")
    f["key"] = np.array([b"k0", b"k1"], dtype="S2")
    f["phase"] = np.array([b"design", b"design"], dtype="S6")
    f["seed"] = np.array([1, 2], dtype=np.uint64)
    f["round"] = np.array([0, 0], dtype=np.int32)
    f["params"] = np.array([[0.1, 0.2], [0.2, 0.3]])
    for name in ("value", "std_error", "wall_time_s"):
        f[name] = np.array([20.0, 21.0])
    f["sequence"] = np.array([0, 1], dtype=np.int64)
PY
# Seed for the run reader: a small beltlab run file (the impact scene with its series), written by
# the normal build (`scripts/beltlab-setup test` makes build/beltlab). The corpus folder is named
# by the file format (run2 = beltlab-run-2), so inputs grown from an older format's seed go with it.
[ -f bench/work/fuzz/run2_corpus/impact.h5 ] ||
  build/beltlab run data/scenes/impact.toml --out bench/work/fuzz/run2_corpus/impact.h5 --quiet
echo "machine: $(nproc) cores, $(date -u +%F); $secs s per target, one process"
for t in scene_reader run_reader results_reader runs_file; do
  corpus=bench/work/fuzz/${t%_reader}_corpus
  [[ $t == run_reader ]] && corpus=bench/work/fuzz/run2_corpus
  [[ $t == results_reader ]] && corpus=bench/work/fuzz/results_corpus
  [[ $t == runs_file ]] && corpus=bench/work/fuzz/runs_file_corpus
  max_len=4096
  # HDF5 files are larger than scene files
  [[ $t == results_reader || $t == runs_file ]] && max_len=16384
  [[ $t == run_reader ]] && max_len=131072
  log=bench/work/fuzz/$t.log
  set +e
  # A fresh folder per run for what it finds, so the count is this run's. Allocations too large
  # to make return null, as malloc does outside the sanitizer (libhdf5 asks for what a damaged
  # size field says, checks the null and fails the call: an InputError for beltlab). Leaks inside
  # libhdf5 on damaged headers are suppressed by module (fuzz/lsan_libhdf5.supp says why).
  art=bench/work/fuzz/artifacts-$stamp/$t
  mkdir -p "$art"
  # The HDF5 targets meet libhdf5's own memory errors on damaged files (beltlab contains them in
  # a child process, see below): they fuzz in fork mode and go on past what they find, so a run
  # covers its whole time and counts every distinct input found.
  keep_going=()
  [[ $t != scene_reader ]] && keep_going=(-fork=1 -ignore_crashes=1 -ignore_ooms=1 -ignore_timeouts=1)
  ASAN_OPTIONS=allocator_may_return_null=1 \
  LSAN_OPTIONS=suppressions=fuzz/lsan_libhdf5.supp:print_suppressions=0 ./build-fuzz/fuzz/fuzz_$t "$corpus" -max_total_time="$secs" -timeout=30 -max_len=$max_len \
    -artifact_prefix="$art/" "${keep_going[@]}" > "$log" 2>&1
  rc=$?
  set -e
  # "Done N runs in T second(s)" ends a run that found nothing; the counts tolerate no match
  # (under pipefail a grep or ls without match would end the script).
  execs=$({ grep -o "Done [0-9]* runs" "$log" || grep -Eo "#[0-9]+" "$log" || true; } | tail -1 |
    tr -dc '0-9')
  crashes=$({ ls "$art" 2> /dev/null || true; } | wc -l)
  echo "fuzz_$t: exit $rc, $execs executions, $crashes crashes in-process"
  # The targets parse in-process (libFuzzer needs the library's coverage); beltlab itself parses
  # a user's HDF5 file in a child process (fullmodel/io/isolated_reader.hpp). Every input found
  # is replayed through the release binary's reader of that kind: contained = an input error
  # (exit 2) naming the file within the time limit; anything else (a signal, a hang past 150 s,
  # another exit code) escaped.
  [[ $t == scene_reader ]] && continue
  contained=0 escaped=0
  for f in "$art"/*; do
    [ -e "$f" ] || continue
    set +e
    if [[ $t == run_reader ]]; then
      timeout 150 build/beltlab run data/scenes/slice.toml --set "slice.belt_file=\"$f\"" \
        > /dev/null 2>&1
    elif [[ $t == runs_file ]]; then
      # A restarted calibration reading the input as its runs file (a fresh report path each).
      timeout 150 build/beltlab calibrate data/calibration/hettler_grit.toml --quiet \
        --runs "$f" --json "bench/work/fuzz/replay-$stamp-$(basename "$f").json" > /dev/null 2>&1
    else
      timeout 150 build/beltlab fit-repose "$f" > /dev/null 2>&1
    fi
    code=$?
    set -e
    if [[ $code == 2 ]]; then contained=$((contained + 1)); else
      escaped=$((escaped + 1))
      echo "  escaped (exit $code): $f"
    fi
  done
  echo "fuzz_$t: replayed through build/beltlab: $contained contained, $escaped escaped"
done
