#!/usr/bin/env bash
# DEM benchmarks (speed against LIGGGHTS, scaling, memory). Each prints the figures it measured with the machine
# and the command; paste them into bench/RESULTS.md.
#   bench/dem_benchmarks.sh liggghts   settled bed, beltlab vs LIGGGHTS 3.8, one core each
#   bench/dem_benchmarks.sh sidebyside [settled|polydisperse]
#                                      beltlab and LIGGGHTS 3.8 started together, pinned to one core
#                                      each: timed-phase rates and whole-run CPU times, their ratios
#                                      (DELAY=s: beltlab starts s seconds after LIGGGHTS)
#   bench/dem_benchmarks.sh threads    1 -> 2 threads on the settled bed
#   bench/dem_benchmarks.sh speedup    1 -> 2 threads measured side by side in one run: the timed
#                                      steps of the scaling bed in blocks (BLOCK=100 steps) at one
#                                      thread and at two in turn (SIZES="20000 200000")
#   bench/dem_benchmarks.sh scaling    cost per step against N = 1k ... 100k, memory per particle
#                                      (SIZES="1000 200000" for other N, THREADS=2 for two threads:
#                                      then compare wall times, the CPU time is both cores')
# Run on an otherwise idle machine; the script installs LIGGGHTS (Debian package) if missing.
set -euo pipefail
cd "$(dirname "$0")/.."
BELTLAB=${BELTLAB:-build/beltlab}
WORK=bench/work
mkdir -p "$WORK"
machine() {
  echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), $(date -u +%F)"
}
json() { /usr/bin/python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print(d[sys.argv[2]])" "$@"; }

case "${1:-}" in
liggghts)
  command -v liggghts > /dev/null || bash scripts/install_packages.sh --bench
  machine
  ( cd "$WORK" && cp ../../../shared/reference/liggghts/in.settled_bed . 2>/dev/null ||
      cp /work/shared/reference/liggghts/in.settled_bed . ; \
    OMP_NUM_THREADS=1 /usr/bin/time -f "%e s wall" liggghts -in in.settled_bed -log log.settled_bed > liggghts.out )
  # LIGGGHTS prints one 'Loop time of T on P procs for N steps with A atoms' per run command.
  read -r lt lsteps latoms < <(grep "Loop time" "$WORK/log.settled_bed" | tail -1 |
                               awk '{print $4, $9, $12}')
  lrate=$(/usr/bin/python3 -c "print($latoms*$lsteps/$lt)")
  $BELTLAB run bench/scenes/settled_bed.toml --threads 1 --quiet --overwrite \
    --json "$WORK/beltlab_settled_bed.json"
  bt=$(json "$WORK/beltlab_settled_bed.json" measure_wall_time_s)
  bsteps=$(json "$WORK/beltlab_settled_bed.json" measure_steps)
  bn=$(json "$WORK/beltlab_settled_bed.json" particles)
  brate=$(json "$WORK/beltlab_settled_bed.json" settled_particle_steps_per_s)
  echo "LIGGGHTS 3.8 (1 rank): $latoms particles, $lsteps steps of the settled bed in $lt s = $lrate particle-steps/s"
  echo "beltlab (1 thread):    $bn particles, $bsteps steps of the settled bed in $bt s = $brate particle-steps/s"
  /usr/bin/python3 -c "print('ratio beltlab/LIGGGHTS = %.2f (goal >= 1.5)' % ($brate/$lrate))"
  ;;
sidebyside)
  command -v liggghts > /dev/null || bash scripts/install_packages.sh --bench
  [[ $(nproc) -ge 2 ]] || { echo "sidebyside needs two cores" >&2; exit 2; }
  case "${2:-settled}" in
    settled) scene=bench/scenes/settled_bed.toml
             input=../shared/reference/liggghts/in.settled_bed
             [[ -f $input ]] || input=/work/shared/reference/liggghts/in.settled_bed ;;
    polydisperse) scene=bench/scenes/polydisperse_bed.toml
                  input=bench/liggghts/in.polydisperse_bed ;;
    *) echo "usage: bench/dem_benchmarks.sh sidebyside [settled|polydisperse]" >&2; exit 2 ;;
  esac
  name=$(basename "$input" | sed 's/^in\.//')
  machine
  echo "beltlab: $BELTLAB ($($BELTLAB --version 2>/dev/null | head -1));" \
    "LIGGGHTS: $(command -v liggghts)"
  echo "scene: $scene; LIGGGHTS input: $input"
  cp "$input" "$WORK/in.$name"
  # Both started at once, LIGGGHTS on core 0 and beltlab on core 1, each single-threaded, so that
  # both see the same machine state; the CPU times are each process's user + system time.
  ( cd "$WORK" && OMP_NUM_THREADS=1 taskset -c 0 /usr/bin/time -f "%U %S %e" -o time.liggghts \
      liggghts -in "in.$name" -log "log.$name" > "liggghts_$name.out" ) &
  lpid=$!
  # DELAY=s starts beltlab s seconds later, so that its timed phase (the run's last steps) can
  # run beside LIGGGHTS's instead of after LIGGGHTS's pour.
  sleep "${DELAY:-0}"
  OMP_NUM_THREADS=1 taskset -c 1 /usr/bin/time -f "%U %S %e" -o "$WORK/time.beltlab" \
    $BELTLAB run "$scene" --threads 1 --quiet --overwrite --json "$WORK/beltlab_$name.json"
  wait $lpid
  read -r lt lsteps latoms < <(grep "Loop time" "$WORK/log.$name" | tail -1 |
                               awk '{print $4, $9, $12}')
  /usr/bin/python3 - "$WORK" "$name" "$lt" "$lsteps" "$latoms" <<'PY'
import json, sys
work, name = sys.argv[1], sys.argv[2]
lt, lsteps, latoms = float(sys.argv[3]), int(sys.argv[4]), int(sys.argv[5])
lu, ls, lw = map(float, open(f"{work}/time.liggghts").read().split()[-3:])
bu, bs, bw = map(float, open(f"{work}/time.beltlab").read().split()[-3:])
d = json.load(open(f"{work}/beltlab_{name}.json"))
lrate = latoms * lsteps / lt
brate = d["settled_particle_steps_per_cpu_s"]
bsteps, bn = d["steps"], d["particles"]
print(f"LIGGGHTS 3.8: {latoms} particles; timed {lsteps} steps in {lt:.2f} s"
      f" = {lrate/1e6:.2f} M particle-steps/s; whole run CPU {lu+ls:.1f} s (wall {lw:.1f} s)")
print(f"beltlab:      {bn} particles; timed {d['measure_steps']} steps in"
      f" {d['measure_cpu_time_s']:.2f} s CPU = {brate/1e6:.2f} M particle-steps/s;"
      f" whole run CPU {bu+bs:.1f} s (wall {bw:.1f} s), {bsteps} steps")
whole = (bn / (bu + bs)) / (latoms / (lu + ls))
print(f"ratio beltlab/LIGGGHTS per core: timed phase {brate/lrate:.2f}, whole run {whole:.2f}"
      " (goal >= 2)")
# The whole-run ratio is of particles per CPU second over the same number of steps: the two
# insertions place slightly different counts (random sequential insertion against insert/pack).
PY
  ;;
threads)
  machine
  # The settled bed with a shorter settling (0.4 s) so that the pair of runs takes minutes.
  for t in 1 2; do
    $BELTLAB run bench/scenes/settled_bed.toml --threads $t --quiet --overwrite \
      --set packing.settle_time=0.4 --json "$WORK/threads_$t.json"
    echo "threads $t: $(json "$WORK/threads_$t.json" settled_particle_steps_per_s) particle-steps/s (settled bed)"
  done
  /usr/bin/python3 -c "
import json
a=json.load(open('$WORK/threads_1.json'))['settled_particle_steps_per_s']
b=json.load(open('$WORK/threads_2.json'))['settled_particle_steps_per_s']
print('speed-up 1 -> 2 threads = %.2f (goal >= 1.7)' % (b/a))"
  ;;
speedup)
  machine
  # Runs taken minutes apart see the host in different states (bench/RESULTS.md): here the two
  # thread counts alternate every BLOCK steps of one run (packing.speedup_block_steps), so that
  # the host's drift falls on both alike.
  echo "N  block  steps(1 thread)  ms_per_step(1)  steps(2 threads)  ms_per_step(2)  speed-up"
  for n in ${SIZES:-20000 200000}; do
    side=$(/usr/bin/python3 -c "import math; print(round(math.sqrt($n*math.pi/6*0.004**3/(0.25*0.057))+0.004,4))")
    $BELTLAB run bench/scenes/settled_bed.toml --threads 2 --quiet --overwrite \
      --set packing.particles=$n --set "packing.box_size=[$side, $side, 0.3]" \
      --set packing.fill_top=0.06 --set packing.settle_time=0.15 \
      --set packing.measure_time=${MEASURE:-0.06} --set packing.speedup_block_steps=${BLOCK:-100} \
      --json "$WORK/speedup_$n.json"
    /usr/bin/python3 -c "
import json
d=json.load(open('$WORK/speedup_$n.json'))
s1, w1 = d['measure_one_thread_steps'], d['measure_one_thread_wall_time_s']
s2, w2 = d['measure_threads_steps'], d['measure_threads_wall_time_s']
print(d['particles'], ${BLOCK:-100}, s1, round(1e3*w1/s1, 3), s2, round(1e3*w2/s2, 3),
      round(d['measure_thread_speedup'], 3), '(goal >= 1.8)')"
  done
  ;;
scaling)
  machine
  # One thread: the process CPU time of the measured phase is the per-core cost, robust to other
  # load on the machine (wall time is printed too).
  echo "N  box_m  steps  wall_s  cpu_s  us_per_step(cpu)  ns_per_particle_step(cpu)  bytes_per_particle"
  for n in ${SIZES:-1000 3000 10000 30000 100000}; do
    # Box side grows with sqrt(N) so that the bed height (and so the contact count per particle)
    # stays the same: the 6 cm fill region holds the N spheres at a solid fraction of 0.25
    # (about 6 layers once settled); they settle for 0.15 s before 1000 steps are timed.
    side=$(/usr/bin/python3 -c "import math; print(round(math.sqrt($n*math.pi/6*0.004**3/(0.25*0.057))+0.004,4))")
    $BELTLAB run bench/scenes/settled_bed.toml --threads "${THREADS:-1}" --quiet --overwrite \
      --set packing.particles=$n --set "packing.box_size=[$side, $side, 0.3]" \
      --set packing.fill_top=0.06 --set packing.settle_time=0.15 --set packing.measure_time=0.02 \
      --json "$WORK/scaling_$n.json"
    /usr/bin/python3 -c "
import json
d=json.load(open('$WORK/scaling_$n.json'))
w=d['measure_wall_time_s']; t=d['measure_cpu_time_s']; s=d['measure_steps']; n=d['particles']
print(n, '$side', s, round(w,3), round(t,3), round(1e6*t/s,1), round(1e9*t/s/n,1), round(d['memory_bytes_per_particle']))"
  done
  ;;
*)
  echo "usage: bench/dem_benchmarks.sh liggghts|sidebyside|threads|speedup|scaling" >&2
  exit 2
  ;;
esac
