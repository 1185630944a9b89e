#!/usr/bin/env bash
# What CI checks, in order: formatting, lints on every target, the tests,
# and the docs. One command, the same everywhere.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo fmt --all -- --check
cargo clippy --workspace --all-targets --locked -- -D warnings
./scripts/test.sh
RUSTDOCFLAGS="-D warnings" cargo doc --workspace --no-deps --locked
