#!/usr/bin/env bash
# cargo-deny, pinned: licences (deny.toml's allow-list), bans (duplicates warn), sources
# (crates.io only), and advisories where a RustSec database is on disk.
#
# Exit 0: the checks that could run passed; 1: a check failed; 2: cargo-deny could not be
# installed here (said loudly; .ci/run skips the step then, as it does a missing bare-metal
# target).
#
# Advisories: the RustSec database is a git repository on GitHub, which this project's
# machines cannot reach, and no package registry here serves it. So the advisories check runs
# only where a copy is already at cargo-deny's database path (below; e.g. a clone of
# https://github.com/rustsec/advisory-db made on a machine with the network), with --offline,
# and is otherwise SKIPPED with a line that says so. Yanked crates are part of that check.
set -euo pipefail
cd "$(dirname "$0")/.."

version=0.22.3
have=$(cargo deny --version 2>/dev/null | awk '{print $2}' || true)
if [ "$have" != "$version" ]; then
  echo "deny: installing cargo-deny $version (from crates.io, --locked; a few minutes)"
  if ! cargo install --locked cargo-deny --version "$version" >/tmp/cargo-deny-install.log 2>&1; then
    tail -20 /tmp/cargo-deny-install.log
    echo "deny: could not install cargo-deny $version here"
    exit 2
  fi
fi
cargo deny --version

cargo deny --locked check --hide-inclusion-graph licenses bans sources

db="${CARGO_HOME:-$HOME/.cargo}/advisory-dbs/advisory-db-3157b0e258782691"
if git -C "$db" rev-parse HEAD >/dev/null 2>&1; then
  echo "deny: advisories from the local database $db ($(git -C "$db" log -1 --format=%cs))"
  cargo deny --locked --offline check --hide-inclusion-graph advisories
else
  echo "deny: advisories SKIPPED: no RustSec advisory database at $db, and none can be fetched"
  echo "      here (github.com is unreachable; no registry serves it). Put a clone of"
  echo "      rustsec/advisory-db there to run it (CONTRIBUTING.md)."
fi
