#!/usr/bin/env bash
# The main job: installs what is missing, builds, and runs the paper's study into out/paper
# (or the folder given first; further arguments go to `batwing paper`, e.g.
# `bash scripts/paper.sh out/quick --speeds 5 --twist 1,3 --fold 0,45,90`).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cargo build --release --bin batwing
out="${1:-out/paper}"
shift || true
./target/release/batwing paper --out "$out" "$@"
echo "open $out/report.md: the findings, with the maps and figures embedded"
