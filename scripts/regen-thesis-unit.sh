#!/usr/bin/env bash
# Regenerate crates/config/thesis-unit.toml (configs/thesis-unit.toml links to it) from the
# `#[param(default = …, source = …)]` declarations. The file is output: edit a default at its
# declaration, run this, commit both. `cargo test -p sdu-config` fails while they differ.
set -euo pipefail
cd "$(dirname "$0")/.."
SDU_REGEN_THESIS_UNIT=1 cargo test -q -p sdu-config --lib -- \
  tests::the_embedded_file_is_generated_from_the_declarations --exact >/dev/null
cargo test -q -p sdu-config --lib -- tests::the_embedded_file >/dev/null
echo "regenerated crates/config/thesis-unit.toml"
