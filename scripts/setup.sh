#!/usr/bin/env bash
# Installs what BatWing needs on a fresh Debian machine with the Rust toolchain:
# system packages (libclang for the fmi crates' bindgen, fontconfig for plot text,
# iproute2 for the netns test, faketime for the bridge's stamp test) and a Python venv in .venv with FMPy, the mcap reader and
# eclipse-zenoh for the interoperability tests.
# Idempotent: skips what is already there.
set -euo pipefail
cd "$(dirname "$0")/.."

need_apt=()
dpkg -s libclang-dev >/dev/null 2>&1 || need_apt+=(libclang-dev)
dpkg -s libfontconfig1-dev >/dev/null 2>&1 || need_apt+=(libfontconfig1-dev)
dpkg -s fonts-dejavu-core >/dev/null 2>&1 || need_apt+=(fonts-dejavu-core)
dpkg -s binutils >/dev/null 2>&1 || need_apt+=(binutils)
# `ip netns`, veth and bridge links of the deployment test (tests/netns.rs).
dpkg -s iproute2 >/dev/null 2>&1 || need_apt+=(iproute2)
# libfaketime: a bridge run whose wall clock is ahead (tests/bridge_stamps.rs).
dpkg -s faketime >/dev/null 2>&1 || need_apt+=(faketime)
# The FMU's portability check (scripts/fmu_portable_check.sh) builds a Debian 11 root.
dpkg -s debootstrap >/dev/null 2>&1 || need_apt+=(debootstrap)
if [ ${#need_apt[@]} -gt 0 ]; then
  echo "setup: installing ${need_apt[*]}"
  SUDO=""; [ "$(id -u)" -eq 0 ] || SUDO=sudo
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq "${need_apt[@]}"
fi

if [ ! -x .venv/bin/python ] || ! .venv/bin/python -c "import fmpy, mcap, ziglang, zenoh" >/dev/null 2>&1 \
  || [ ! -x .venv/bin/cargo-zigbuild ]; then
  echo "setup: creating .venv with FMPy, mcap, eclipse-zenoh, cargo-zigbuild and ziglang"
  python3 -m venv .venv
  .venv/bin/pip install -q --upgrade pip
  .venv/bin/pip install -q -r scripts/requirements.txt
fi
echo "setup: done"
