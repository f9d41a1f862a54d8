#!/usr/bin/env bash
# The belt's factorisations under two builds (their BLAS, their orderings): the same scenes run
# by two beltlab binaries in turn (A B A B ...), each run's wall time and its time in the sparse
# factorisations (factorise_time_s: CHOLMOD's supernodes and UMFPACK's fronts, where the BLAS
# works).
#   bench/fem/blas_before_after.sh OLD_BELTLAB NEW_BELTLAB OUT_DIR [REPEATS] [THREADS]
# The cases: the coarse trough point of bench/coupling/fidelity.sh (FEM 84 % of its time), the
# shipped empty trough (the belt alone: 8611 dofs, UMFPACK's LU in most Newton steps), the
# shipped empty pipe (8214 dofs, formed from the flat belt) and the fine trough point (the
# shipped bulk, DEM 70 %). Run it on a free machine: the two binaries share it only in turn,
# never at once.
set -euo pipefail
old="$1"; new="$2"; out="$3"; repeats="${4:-3}"; threads="${5:-2}"
here="$(cd "$(dirname "$0")/../.." && pwd)"
scenes="$here/data/scenes"
mkdir -p "$out"
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs);" \
  "load before: $(cut -d' ' -f1-3 /proc/loadavg)"
for b in "$old" "$new"; do
  blas=$(ldd "$b" | grep -oE 'lib(openblas|f77blas|blas)\.so[^ ]* => [^ ]*' | tr '\n' ' ')
  echo "$b: BLAS $blas"
done
window=(--set run.settle_time=0.4 --set run.transport_time=0.3 --set run.measure_time=0.2)
run_case() {  # name, then beltlab run arguments
  local name="$1"
  shift
  for ((r = 1; r <= repeats; ++r)); do
    for which in old new; do
      local bin="$old"
      [[ $which == new ]] && bin="$new"
      local json="$out/$name.$which.$r.json"
      "$bin" run "$@" --threads "$threads" --seed 11 --quiet --overwrite --json "$json" > /dev/null
      python3 - "$json" "$name" "$which" <<'EOF'
import json, sys
d = json.load(open(sys.argv[1]))
print(f"{sys.argv[2]:8s} {sys.argv[3]:3s} wall {d['wall_time_s']:7.2f} s, factorisations "
      f"{d['factorise_time_s']:6.2f} s ({d['cholmod_factorisations']} CHOLMOD, "
      f"{d['umfpack_factorisations']} UMFPACK), {d['newton_iterations']} Newton iterations")
EOF
    done
  done
}
run_case coarse "$scenes/trough.toml" "${window[@]}" --set 'bulk.diameters=[0.04]' \
  --set 'bulk.mass_fractions=[1.0]' --set mesh.element_width=0.1
run_case empty "$scenes/trough_empty.toml"
run_case pipe "$scenes/pipe_empty.toml"
run_case fine "$scenes/trough.toml" "${window[@]}"
