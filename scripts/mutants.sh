#!/usr/bin/env bash
# The controller's mutation-testing figure of docs/testing.md: `cargo mutants` over the
# controller's logic (faults, supervisor, levelling, limits, kinematics, laws, plunger), one
# file per run, killed only by the controller's own tests (`--test-package sdu-control`),
# then a table of mutants / caught / missed / unviable / timeout per file and the score.
#
#   scripts/mutants.sh [FILE...]     # default: the seven files below (paths in crates/control/src)
#   scripts/mutants.sh crates/model/src/strut/*.rs   # any crate's files, from the root: its own tests
#
# Not in CI: it takes about an hour on the 2-core VM (558 mutants, ~5 s each).
# Needs cargo-mutants (`cargo install cargo-mutants --locked`; 27.1 used).
# Environment: OUT_DIR (default /tmp/sdu-mutants; one mutants.out per file below it),
# JOBS (default 1: parallel builds on a shared 2-core machine only time out),
# TIMEOUT_MULTIPLIER (default 5, of the unmutated test time; a loaded machine needs room),
# MIN_TEST_TIMEOUT_S (default 60).
# Exit status: 0 when no mutant was missed or timed out, 1 otherwise (the equivalent
# mutants listed in docs/testing.md are expected to be missed), 2 when a run failed.
set -uo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${OUT_DIR:-/tmp/sdu-mutants}
jobs=${JOBS:-1}
mult=${TIMEOUT_MULTIPLIER:-5}
min_timeout=${MIN_TEST_TIMEOUT_S:-60}
if [ $# -gt 0 ]; then
    files=("$@")
else
    files=(supervisor.rs levelling.rs drive/limits.rs fault.rs drive/kinematics.rs
        damping/laws.rs damping/plunger.rs)
fi
if ! cargo mutants --version >/dev/null 2>&1; then
    echo "mutants: cargo-mutants is missing (cargo install cargo-mutants --locked)" >&2
    exit 2
fi
mkdir -p "$out"
count() { if [ -f "$1" ]; then grep -c . "$1"; else echo 0; fi; }
rows=()
status=0
tot_n=0 tot_c=0 tot_m=0 tot_u=0 tot_t=0
for f in "${files[@]}"; do
    case $f in
        crates/*) src=$f ;;
        *) src=crates/control/src/$f ;;
    esac
    if [ ! -f "$root/$src" ]; then
        echo "mutants: no such file $src (give paths below crates/control/src, or from the root)" >&2
        exit 2
    fi
    # The file's own crate: its tests are the ones that must catch the mutant.
    crate_dir=$root/$(echo "$src" | cut -d/ -f1-2)
    pkg=$(sed -n 's/^name = "\(.*\)"/\1/p' "$crate_dir/Cargo.toml" | head -1)
    dir=$out/$(echo "$f" | tr / _ | sed 's/\.rs$//')
    echo "== $src ($pkg) -> $dir/mutants.out" >&2
    (cd "$root" && cargo mutants -p "$pkg" --test-package "$pkg" --file "$src" \
        -j "$jobs" --timeout-multiplier "$mult" --minimum-test-timeout "$min_timeout" \
        --output "$dir" >&2)
    rc=$?
    # cargo-mutants: 0 all caught, 2 some missed, 3 some timed out; anything else failed.
    case $rc in
        0) ;;
        2 | 3) status=1 ;;
        *)
            echo "mutants: cargo mutants failed on $src (exit $rc), see $dir/mutants.out" >&2
            exit 2
            ;;
    esac
    m=$dir/mutants.out
    c=$(count "$m/caught.txt") x=$(count "$m/missed.txt")
    u=$(count "$m/unviable.txt") t=$(count "$m/timeout.txt")
    n=$((c + x + u + t))
    rows+=("$(printf '| `%s` | %d | %d | %d | %d | %d |' "$f" "$n" "$c" "$x" "$u" "$t")")
    tot_n=$((tot_n + n)) tot_c=$((tot_c + c)) tot_m=$((tot_m + x))
    tot_u=$((tot_u + u)) tot_t=$((tot_t + t))
done
echo "| file | mutants | caught | missed | unviable | timeout |"
echo "|---|---|---|---|---|---|"
printf '%s\n' "${rows[@]}"
printf '| all | %d | %d | %d | %d | %d |\n' "$tot_n" "$tot_c" "$tot_m" "$tot_u" "$tot_t"
viable=$((tot_n - tot_u))
if [ "$viable" -gt 0 ]; then
    # Score: the viable mutants the tests detect (caught, or timed out: a hang is a failure).
    awk -v d=$((tot_c + tot_t)) -v v="$viable" \
        'BEGIN { printf "score: %d / %d viable = %.1f %%\n", d, v, 100 * d / v }'
fi
for f in "${files[@]}"; do
    m=$out/$(echo "$f" | tr / _ | sed 's/\.rs$//')/mutants.out
    [ -s "$m/missed.txt" ] && { echo "missed in $f:"; sed 's/^/  /' "$m/missed.txt"; }
    [ -s "$m/timeout.txt" ] && { echo "timed out in $f:"; sed 's/^/  /' "$m/timeout.txt"; }
done
exit $status
