#!/usr/bin/env bash
# The independent peers of SDU (CI runs this), pinned, in a virtual environment this script
# creates from PyPI: pymodbus as a client of `sdu hil serve` and as a server standing in for
# the PLC under `sdu io read` and `sdu run`, and as the codec of a PLC that fails on its own
# schedule under `sdu run` (the safe image on the wire, judged from its request log); the
# MCAP reader on a recording of `sdu sil`;
# pyarrow's Parquet reader on `sdu sweep --out FILE.parquet`, against the CSV of the same sweep.
#
#   scripts/peers/run.sh [SDU_BINARY]     # default: target/release/sdu, built if missing
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
sdu=${1:-$root/target/release/sdu}
if [[ ! -x $sdu ]]; then
    (cd "$root" && cargo build --release -p sdu-cli >&2)
fi
sdu=$(cd "$(dirname "$sdu")" && pwd)/$(basename "$sdu")
python=$("$here/setup.sh")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$here"
echo "== pymodbus client against sdu hil serve"
"$python" hil_client.py "$sdu" "$work"
echo "== pymodbus server standing in for the PLC"
"$python" plc_stand_in.py "$sdu"
echo "== a PLC that closes, stalls, refuses and answers for another unit id under sdu run --lockstep"
"$python" plc_faults.py "$sdu" "$work"
echo "== the MCAP reader Foxglove publishes, on a recording of sdu sil --record"
"$python" mcap_check.py "$sdu" "$work"
echo "== pyarrow's Parquet reader on sdu sweep --out FILE.parquet, against the CSV"
"$python" parquet_check.py "$sdu" "$work"
