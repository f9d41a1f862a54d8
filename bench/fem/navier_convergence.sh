#!/bin/sh
# Navier plate: centre deflection error against the double series and run
# time over the mesh refinements 4, 8, 16, 32 (the [fem] test prints the table).
# Usage (from the repository root): bench/fem/navier_convergence.sh [build-dir]
BUILD=${1:-build}
echo "machine: $(nproc) cores; load average: $(cut -d' ' -f1-3 /proc/loadavg)"
"$BUILD/tests/beltlab_tests" "Navier plate*" | grep -v '^$' | grep -v -E '^(=|Filters|All tests)'
