#!/bin/sh
# The trough_empty static solve with > 10 k dofs (element size
# BENCH_ELEMENT, default 0.02 m: 13 158 dofs). Prints the time per Newton iteration split into
# assembly (with line-search residuals) and linear solve, and a bare CHOLMOD factorise + solve
# of the same (final) tangent. Frictionless, so every Newton system is symmetric (CHOLMOD).
# Then the trough_empty scene itself (friction on: UMFPACK) for its wall time.
# Usage (from the repository root): bench/fem/trough_newton.sh [build-dir]
set -e
BUILD=${1:-build}
echo "machine: $(nproc) cores, $(uname -m); load average: $(cut -d' ' -f1-3 /proc/loadavg)"
"$BUILD/bench/fem/fem_bench" trough
"$BUILD/beltlab" run data/scenes/trough_empty.toml --json /tmp/beltlab_trough_bench.json --overwrite --quiet
python3 - <<'PY'
import json
d = json.load(open("/tmp/beltlab_trough_bench.json"))
print("trough_empty scene: dofs %d, Newton iterations %d, wall %.1f s, factorise %.1f s (%d CHOLMOD, %d UMFPACK)" % (
    d["dofs"], d["newton_iterations"], d["wall_time_s"], d["factorise_time_s"],
    d["cholmod_factorisations"], d["umfpack_factorisations"]))
PY
