#!/usr/bin/env bash
# Runs every test of the project: Rust unit and integration tests.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo test --release
