#!/usr/bin/env bash
# Probes of the host's state for two-thread figures (bench/RESULTS.md, "DEM: the two thread
# counts side by side"): whether the two threads have two cores' arithmetic (fma_throughput),
# how long a cache line takes between them (line_round_trip), and what the force kernel's
# thread buffers cost when their lines cross the cores (force_buffer_model, N particles).
#   bench/machine/host_probes.sh [N ...]
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
work="$here/../work/machine"
mkdir -p "$work"
for p in fma_throughput line_round_trip force_buffer_model; do
  gcc -O2 -fopenmp -march=native "$here/$p.c" -o "$work/$p"
done
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), $(date -u '+%F %T') UTC"
"$work/fma_throughput"
"$work/line_round_trip"
for n in "${@:-20000 200000}"; do "$work/force_buffer_model" "$n"; done
