# Sourced by the ROM benchmark scripts: build_bench BUILD_DIR TARGET builds one benchmark (its log
# shown only on failure); print_machine ROOT says on what machine and commit the figures are.
build_bench() {
  local log
  log="$(mktemp)"
  if ! cmake --build "$1" --target "$2" -j 2 > "$log" 2>&1; then
    tail -40 "$log"
    rm -f "$log"
    exit 1
  fi
  rm -f "$log"
}
print_machine() {
  echo "machine: $(lscpu | sed -n 's/^Model name: *//p') ($(nproc) cores), load average $(cut -d' ' -f1-3 /proc/loadavg)"
  echo "commit: $(git -C "$1" rev-parse --short HEAD)"
}
