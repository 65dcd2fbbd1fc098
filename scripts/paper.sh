#!/usr/bin/env bash
# The main job: installs what is missing, builds, and runs the paper's study into out/paper.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cargo build --release --bin batwing
./target/release/batwing paper --out "${1:-out/paper}"
