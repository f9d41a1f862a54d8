#!/usr/bin/env bash
# Every shipped scene (data/scenes/*.toml) killed by SIGKILL inside each of its phases, resumed
# and compared with the unbroken run, dataset by dataset (scripts/check_resume_bitwise.py): the
# claim of docs/restart.md, "Resume at shipped settings", at the shipped files' settings (no
# --set, 2 threads) rather than at the tests' small cases.
#   scripts/check_resume_all_scenes.sh BELTLAB [SCENE ...]    (default: every scene, in the order below)
#   SLICE_BELT=trough.h5 scripts/check_resume_all_scenes.sh BELTLAB slice
# The slice's stored belt is the trough check's unbroken run; without the trough among the
# scenes, SLICE_BELT names a trough results file made by the same binary, or a plain trough run
# makes one.
# Copy BELTLAB somewhere first (cp build/beltlab /tmp/resume_beltlab): a rebuild during the hour
# of runs would change the binary between the unbroken and the resumed run. Prints the checker's
# lines and each scene's wall time; exits 1 if any comparison failed.
# Where to kill: --kill-in PHASE:K, K solver steps into phase PHASE (0-based, the phase lists of
# docs/restart.md), chosen inside each phase of the shipped run: DEM scenes count DEM steps, the
# trough coupled steps, the static scenes converged load increments.
set -uo pipefail
if (($# < 1)); then
  echo "usage: $0 BELTLAB [SCENE ...]" >&2
  exit 2
fi
bin="$(realpath "$1")"
shift
here="$(cd "$(dirname "$0")/.." && pwd)"
scenes="$here/data/scenes"
check="$here/scripts/check_resume_bitwise.py"
work="$(mktemp -d /tmp/beltlab_resume_all_XXXXXX)"
trap 'rm -rf "$work"' EXIT
status=0
run() {  # scene-name checker-arguments...
  local name="$1"
  shift
  echo "== $name"
  local t0=$SECONDS
  "$check" "$bin" "$scenes/$name.toml" --threads 2 "$@" || status=1
  echo "$name: $((SECONDS - t0)) s"
}
selected=("$@")
want() {  # scene-name: chosen on the command line, or no scene named there
  ((${#selected[@]} == 0)) && return 0
  local s
  for s in "${selected[@]}"; do [[ $s == "$1" ]] && return 0; done
  return 1
}

want impact && run impact --every 100 --kill-in 0:500 --kill-in 0:1500 --unbroken-twice
want wall_friction && run wall_friction --every 100 --kill-in 0:5000 --kill-in 1:500 \
  --kill-in 2:10000 --unbroken-twice
want bulk_density && run bulk_density --every 1000 --kill-in 0:6000 --kill-in 0:14000 \
  --unbroken-twice
want repose && run repose --every 1000 --kill-in 0:8000 --kill-in 1:15000 \
  --kill-in 2:8000 --unbroken-twice
want belt_span && run belt_span --every 1 --kill-in 0:1 --kill-in 1:1 --unbroken-twice
want trough_empty && run trough_empty --every 1 --kill-in 0:1 --kill-in 1:1 --unbroken-twice
want pipe_empty && run pipe_empty --every 1 --kill-in 0:1 --kill-in 1:4 --kill-in 3:1 \
  --unbroken-twice
# The trough: the default modified Newton, killed in the transport and in the window; its
# unbroken run's belt is the slice's stored belt (slice.belt_file = "out/trough.h5").
mkdir -p "$work/slice/out"
want trough && run trough --every 100 --kill-in 1:400 --kill-in 2:400 \
  --save-unbroken "$work/slice/out/trough.h5"
if want slice; then
  if [[ ! -f $work/slice/out/trough.h5 && -n ${SLICE_BELT:-} ]]; then
    cp "$SLICE_BELT" "$work/slice/out/trough.h5"
  elif [[ ! -f $work/slice/out/trough.h5 ]]; then
    echo "slice: making its belt, $scenes/trough.toml"
    "$bin" run "$scenes/trough.toml" --threads 2 --seed 1 --quiet --out "$work/slice/out/trough.h5" \
      || status=1
  fi
  # The checker runs in the folder that holds out/trough.h5 (the path is relative to it).
  (cd "$work/slice" && run slice --every 1000 --kill-in 0:8000 --kill-in 1:16000 \
    --unbroken-twice && exit $status) || status=1
fi
# The pipe (run.measure_time = 0: settling rounds 0-7, then per static coupling round its bed
# forces and its re-settling, 8-11): in the first settling round, in the first bed forces and in
# the re-settling after them.
want pipe && run pipe --every 250 --kill-in 0:2000 --kill-in 8:500 --kill-in 9:500
# The slow DEM scenes last, without a second unbroken run. The shear cell: compress (0),
# pre-shear (1), unload (2), shear (3), then pre-shear, unload, shear at each further stress.
want packing && run packing --every 1000 --kill-in 0:20000 --kill-in 1:3000
want shear_cell && run shear_cell --every 1000 --kill-in 1:35000 --kill-in 3:17000
exit $status
