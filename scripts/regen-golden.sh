#!/usr/bin/env bash
# Regenerate the golden outputs of crates/cli/tests/e2e/golden/ from the release binary:
# wall-time fields removed, keys sorted (json.dumps(indent=1, sort_keys=True) + newline).
# Only for a deliberate change of the physics or the defaults: say why in golden/README.md.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release -p sdu-cli
bin=target/release/sdu
g=crates/cli/tests/e2e/golden
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
norm() {
  python3 -c '
import json, sys
def strip(v):
    if isinstance(v, dict):
        return {k: strip(x) for k, x in v.items() if k not in ("wall_s", "real_time_factor")}
    if isinstance(v, list):
        return [strip(x) for x in v]
    return v
d = json.load(sys.stdin)
sys.stdout.write(json.dumps(strip(d), indent=1, sort_keys=True) + "\n")'
}
"$bin" compare --format json | norm > "$g/compare.json"
# design and sil exit 1 while a check or scenario fails: their output is still the document.
("$bin" design all --format json || test $? -eq 1) | norm > "$g/design.json"
("$bin" sil --scenario all --format json --out "$tmp/sil" || test $? -eq 1) | norm > "$g/sil.json"
git --no-pager diff --stat -- "$g"
