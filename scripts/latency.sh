#!/usr/bin/env bash
# The wake-up latency figure of docs/io.md: `sdu run` against `sdu hil serve` over loopback
# for 60 s at 100 Hz (sdu run's default) and at 1 kHz, each with `cyclictest` (Debian's
# rt-tests) running alongside at the same interval, then the figure and a table.
#
#   scripts/latency.sh [OUT_DIR]     # default: docs/figures
#
# Needs cyclictest (apt-get install rt-tests; the script installs it when it can).
# Environment: DURATION_S (default 60).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-$root/docs/figures}
dur=${DURATION_S:-60}
mkdir -p "$out"
if ! command -v cyclictest >/dev/null; then
    apt-get install -y -q rt-tests >/dev/null 2>&1 || {
        echo "latency: cyclictest is missing (apt-get install rt-tests)" >&2
        exit 2
    }
fi
(cd "$root" && cargo build -q --release -p sdu-cli && \
    cargo build -q --release -p sdu-runtime --example latency_figure)
sdu=$root/target/release/sdu
work=$(mktemp -d)
trap 'rm -rf "$work"; kill $(jobs -p) 2>/dev/null || true' EXIT
args=()
for rate in 100 1000; do
    port=$((5600 + rate / 100))
    interval_us=$((1000000 / rate))
    timeout_s=0.004
    [[ $rate -ge 1000 ]] && timeout_s=0.0004
    "$sdu" hil serve --listen "127.0.0.1:$port" --duration $((dur + 5)) >"$work/hil-$rate.txt" &
    hil=$!
    sleep 0.5
    cyclictest -q -m -i "$interval_us" -D "${dur}s" -h 20000 --histfile="$work/cyclic-$rate.hist" \
        >"$work/cyclic-$rate.txt" &
    cyc=$!
    "$sdu" run --io "modbus://127.0.0.1:$port" --rate-hz "$rate" --duration "$dur" \
        --set "io.modbus.timeout_s=$timeout_s" --stats "$work/sdu-$rate.json" >"$work/run-$rate.txt"
    wait "$cyc"
    kill "$hil" 2>/dev/null || true
    wait "$hil" 2>/dev/null || true
    cp "$work/sdu-$rate.json" "$out/latency-sdu-$rate.json"
    args+=("$rate" "$work/sdu-$rate.json" "$work/cyclic-$rate.hist")
    echo "== $rate Hz: sdu run"
    grep -E "ticks|latency:|read of|write of" "$work/run-$rate.txt"
    echo "== $rate Hz: cyclictest"
    grep -E "Max Latencies|Avg Latencies|Min Latencies|Histogram Overflows" "$work/cyclic-$rate.hist" || true
done
"$root/target/release/examples/latency_figure" "$out/latency.svg" "${args[@]}"
