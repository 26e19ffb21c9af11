#!/usr/bin/env bash
# Run each cargo-fuzz target of fuzz/ for SECONDS (default 60) and print its executions and
# crashes. Not part of CI (docs/testing.md, "Fuzzing").
#
#   scripts/fuzz.sh [SECONDS] [TARGET...]      e.g. scripts/fuzz.sh 300 road scripts
#
# Needs cargo-fuzz (`cargo install cargo-fuzz --locked`). On a stable toolchain the script
# sets RUSTC_BOOTSTRAP=1 so cargo-fuzz's `-Z` flags are accepted. Built without a sanitizer
# (the workspace denies `unsafe`: a panic, an arithmetic overflow — debug assertions are
# on — a stack overflow or a timeout is what is looked for) and run as one libFuzzer
# process (no -jobs/-fork: the machine is small and shared). The corpus grows in
# fuzz/corpus/TARGET, seeded from fuzz/seeds/TARGET (and configs/ for the loader); a crash is written to
# fuzz/artifacts/TARGET/ and replayed with
#   RUSTC_BOOTSTRAP=1 cargo fuzz run -s none -a TARGET fuzz/artifacts/TARGET/crash-...
set -euo pipefail

seconds="${1:-60}"
shift || true
if [[ $# -gt 0 ]]; then targets=("$@"); else targets=(config_loader road scripts sweep_param); fi

cd "$(dirname "$0")/.."
export RUSTC_BOOTSTRAP="${RUSTC_BOOTSTRAP:-1}"
cargo fuzz build -s none -a

status=0
printf '%-14s %8s %12s %8s %8s\n' target seconds executions exec/s crashes
for t in "${targets[@]}"; do
  mkdir -p "fuzz/corpus/$t" "fuzz/artifacts/$t"
  before=$(find "fuzz/artifacts/$t" -type f | wc -l)
  log="fuzz/artifacts/$t.log"
  set +e
  seeds=("fuzz/seeds/$t")
  max_len=4096
  if [[ $t == config_loader ]]; then
    # The shipped configurations as seeds too (the default file is 33 kB).
    seeds+=(configs)
    max_len=65536
  fi
  cargo fuzz run -s none -a "$t" "fuzz/corpus/$t" "${seeds[@]}" -- \
    -max_total_time="$seconds" -print_final_stats=1 -rss_limit_mb=2048 -max_len="$max_len" \
    -timeout=10 >"$log" 2>&1
  rc=$?
  set -e
  runs=$(grep -oE 'stat::number_of_executed_units: *[0-9]+' "$log" | grep -oE '[0-9]+$' | tail -1)
  rate=$(grep -oE 'stat::average_exec_per_sec: *[0-9]+' "$log" | grep -oE '[0-9]+$' | tail -1)
  crashes=$(($(find "fuzz/artifacts/$t" -type f | wc -l) - before))
  printf '%-14s %8s %12s %8s %8s\n' "$t" "$seconds" "${runs:-?}" "${rate:-?}" "$crashes"
  if [[ $rc -ne 0 || $crashes -gt 0 ]]; then
    status=1
    grep -m8 -E 'panicked|ERROR|SUMMARY|Test unit written' "$log" || tail -5 "$log"
  fi
done
exit $status
