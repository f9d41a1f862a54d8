#!/usr/bin/env bash
# The calibration's wall time with the calibration scenes' phases ending early (the shipped
# settings: the repose lift stops once the tube has cleared the heap, the wall friction cell's
# loading ends once the lid's force is within tolerance and the layer is at rest) against the
# same calibration with the phases run to their full length as before (repose.lift = full,
# wall_friction.load_min_time = its longest loading, 0.1 s). The same binary, both calibrations
# started together, one core each; fresh runs files in OUT.
#   BELTLAB=build/beltlab OUT=/tmp/cal_phases bench/calibration/phases_before_after.sh
set -euo pipefail
here="$(cd "$(dirname "$0")/../.." && pwd)"
beltlab="${BELTLAB:-$here/build/beltlab}"
out="${OUT:-/tmp/beltlab_cal_phases}"
if [[ -e "$out" ]]; then echo "$out exists: remove it or give OUT" >&2; exit 2; fi
mkdir -p "$out/early" "$out/full"
config="$here/data/calibration/hettler_grit.toml"
# The full-phase config: the shipped one with absolute paths and the two settings added to the
# targets' `set` lists.
sed -e "s|\"\.\./|\"$here/data/|g" \
    -e 's|"repose.rest_speed=0.03", "repose.fill_rest_speed=0.03"]|"repose.rest_speed=0.03", "repose.fill_rest_speed=0.03", "repose.lift=full"]|' \
    -e 's|"wall_friction.normal_stress=1000.0"]|"wall_friction.normal_stress=1000.0", "wall_friction.load_min_time=0.1"]|' \
    "$config" > "$out/full/hettler_grit_full_phases.toml"
grep -q 'repose.lift=full' "$out/full/hettler_grit_full_phases.toml"
grep -q 'load_min_time=0.1' "$out/full/hettler_grit_full_phases.toml"
run() {  # dir config
  (cd "$1" && /usr/bin/time -f "%e s wall, %U s user" "$beltlab" calibrate "$2" --json report.json \
     --threads 1 > log.txt 2> time.txt)
}
run "$out/early" "$config" &
run "$out/full" "$out/full/hettler_grit_full_phases.toml" &
wait
for d in early full; do
  echo "== $d: $(tail -n 1 "$out/$d/time.txt")"
  grep -E "DEM runs|mu_s =|mu_r =|mu_w =|target" "$out/$d/log.txt" || true
done
