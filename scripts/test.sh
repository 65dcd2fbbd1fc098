#!/usr/bin/env bash
# The whole test suite: installs what is missing, builds, then runs every test of the workspace.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
export BATWING_PYTHON="$PWD/.venv/bin/python"
# Format and lints before the long build and the tests.
cargo fmt --all --check
cargo clippy --release --workspace --all-targets -- -D warnings
# The same profile and features as scripts/paper.sh's build (workspace-hack/ unifies them), so
# nothing that the main job compiled is compiled again.
cargo test --release --workspace --no-fail-fast
# The shipped FMU: portable build, glibc 2.17 floor, a trimmed wingbeat in a Debian 11 root.
bash scripts/fmu_portable_check.sh
