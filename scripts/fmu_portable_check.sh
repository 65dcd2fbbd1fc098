#!/usr/bin/env bash
# Portability check of the shipped BatWing.fmu, BatWing3.fmu (FMI 3.0), BatWingAutopilot.fmu and BatWingRig.fmu, as a
# fresh clone makes them:
#  1. `batwing fmu build` builds the portable libraries itself (cargo zigbuild, glibc 2.17 floor),
#     strips them and packs them; each FMU is at most 1.5 MB and its binary carries no debug info;
#  2. no symbol of either packed binary needs a GLIBC version above 2.17;
#  3. in a Debian 11 root (glibc 2.31, `debootstrap --variant=minbase bullseye`), the dynamic
#     loader finds every symbol version, and a small C host (built with zig cc for glibc 2.17)
#     loads BatWing.fmu, resolves its 44 functions, trims and flies one wingbeat, with the same
#     result as on this machine; the loader resolves every symbol of BatWingAutopilot.so,
#     BatWing3.so and BatWingRig.so too (BatWingRig.fmu is also stripped, under the floor and
#     `fmpy validate` clean; it is not flown here: it needs a rig);
#  4. BatWing3.so exports the 75 FMI 3.0 functions and no FMI 2.0 one, and a C host of FMI 3.0
#     (fmu/tests/portable/loader3.c) flies the same trimmed wingbeat with it in the Debian 11
#     root as BatWing.so gives on this machine.
# Runs as root (chroot). The Debian root is made once and cached in $BATWING_DEBIAN11_ROOT
# (default /var/cache/batwing/debian11-root); making it takes about two minutes.
set -euo pipefail
cd "$(dirname "$0")/.."
passed=0
ok() { echo "ok   $*"; passed=$((passed + 1)); }
fail() { echo "FAIL $*"; echo "fmu portable check: $passed passed, 1 failed"; exit 1; }

bash scripts/setup.sh >/dev/null
batwing=${BATWING:-target/release/batwing}
[ -x "$batwing" ] || cargo build --release -p batwing
work=target/fmu-portable
rm -rf "$work" && mkdir -p "$work"

"$batwing" fmu build --out "$work/BatWing.fmu"
size=$(stat -c %s "$work/BatWing.fmu")
[ "$size" -le 1572864 ] || fail "BatWing.fmu is $size bytes, more than 1.5 MB"
python3 - "$work" <<'PY'
import sys, zipfile
work = sys.argv[1]
with zipfile.ZipFile(f"{work}/BatWing.fmu") as z:
    z.extract("binaries/linux64/BatWing.so", work)
    z.extract("modelDescription.xml", work)
PY
so="$work/binaries/linux64/BatWing.so"
if readelf -S "$so" | grep -q '\.debug_'; then fail "the packed binary carries debug info"; fi
[ -s target/fmu/BatWing.so.debug ] || fail "no debug info beside the FMU (target/fmu/BatWing.so.debug)"
ok "BatWing.fmu is $size bytes; packed binary $(stat -c %s "$so") bytes, stripped; debug info in target/fmu/BatWing.so.debug"

highest=$(objdump -T "$so" | grep -o 'GLIBC_[0-9][0-9.]*' | sed 's/GLIBC_//' | sort -uV | tail -1)
[ -n "$highest" ] || fail "no GLIBC symbol versions found in $so"
[ "$(printf '%s\n2.17\n' "$highest" | sort -V | tail -1)" = "2.17" ] \
  || fail "the packed binary needs GLIBC_$highest, above the 2.17 floor"
ok "highest GLIBC symbol version of the packed binary: $highest (floor 2.17)"

[ -f "$work/BatWingAutopilot.fmu" ] || fail "batwing fmu build wrote no BatWingAutopilot.fmu beside BatWing.fmu"
asize=$(stat -c %s "$work/BatWingAutopilot.fmu")
[ "$asize" -le 1572864 ] || fail "BatWingAutopilot.fmu is $asize bytes, more than 1.5 MB"
python3 - "$work" <<'PY'
import sys, zipfile
with zipfile.ZipFile(f"{sys.argv[1]}/BatWingAutopilot.fmu") as z:
    z.extract("binaries/linux64/BatWingAutopilot.so", sys.argv[1])
PY
aso="$work/binaries/linux64/BatWingAutopilot.so"
if readelf -S "$aso" | grep -q '\.debug_'; then fail "the packed autopilot binary carries debug info"; fi
ahighest=$(objdump -T "$aso" | grep -o 'GLIBC_[0-9][0-9.]*' | sed 's/GLIBC_//' | sort -uV | tail -1)
[ -n "$ahighest" ] || fail "no GLIBC symbol versions found in $aso"
[ "$(printf '%s\n2.17\n' "$ahighest" | sort -V | tail -1)" = "2.17" ] \
  || fail "the packed autopilot binary needs GLIBC_$ahighest, above the 2.17 floor"
ok "BatWingAutopilot.fmu is $asize bytes, stripped; highest GLIBC symbol version $ahighest (floor 2.17)"

[ -f "$work/BatWing3.fmu" ] || fail "batwing fmu build wrote no BatWing3.fmu beside BatWing.fmu"
size3=$(stat -c %s "$work/BatWing3.fmu")
[ "$size3" -le 1572864 ] || fail "BatWing3.fmu is $size3 bytes, more than 1.5 MB"
python3 - "$work" <<'PY'
import sys, zipfile
with zipfile.ZipFile(f"{sys.argv[1]}/BatWing3.fmu") as z:
    z.extract("binaries/x86_64-linux/BatWing3.so", sys.argv[1])
    assert "documentation/index.html" in z.namelist()
    open(f"{sys.argv[1]}/modelDescription3.xml", "wb").write(z.read("modelDescription.xml"))
PY
so3="$work/binaries/x86_64-linux/BatWing3.so"
if readelf -S "$so3" | grep -q '\.debug_'; then fail "the packed FMI 3.0 binary carries debug info"; fi
highest3=$(objdump -T "$so3" | grep -o 'GLIBC_[0-9][0-9.]*' | sed 's/GLIBC_//' | sort -uV | tail -1)
[ -n "$highest3" ] || fail "no GLIBC symbol versions found in $so3"
[ "$(printf '%s\n2.17\n' "$highest3" | sort -V | tail -1)" = "2.17" ] \
  || fail "the packed FMI 3.0 binary needs GLIBC_$highest3, above the 2.17 floor"
n3=$(objdump -T "$so3" | grep -c ' fmi3[A-Za-z0-9]*$' || true)
n2=$(objdump -T "$so3" | grep -c ' fmi2[A-Za-z0-9]*$' || true)
[ "$n3" -eq 75 ] && [ "$n2" -eq 0 ] || fail "BatWing3.so exports $n3 fmi3 and $n2 fmi2 functions (want 75 and 0)"
ok "BatWing3.fmu is $size3 bytes, stripped; highest GLIBC symbol version $highest3 (floor 2.17); 75 fmi3 exports, no fmi2"

[ -f "$work/BatWingRig.fmu" ] || fail "batwing fmu build wrote no BatWingRig.fmu beside BatWing.fmu"
rsize=$(stat -c %s "$work/BatWingRig.fmu")
python3 - "$work" <<'PY'
import sys, zipfile
with zipfile.ZipFile(f"{sys.argv[1]}/BatWingRig.fmu") as z:
    z.extract("binaries/linux64/BatWingRig.so", sys.argv[1])
    assert "documentation/index.html" in z.namelist()
PY
rso="$work/binaries/linux64/BatWingRig.so"
if readelf -S "$rso" | grep -q '\.debug_'; then fail "the packed rig binary carries debug info"; fi
rhighest=$(objdump -T "$rso" | grep -o 'GLIBC_[0-9][0-9.]*' | sed 's/GLIBC_//' | sort -uV | tail -1)
[ -n "$rhighest" ] || fail "no GLIBC symbol versions found in $rso"
[ "$(printf '%s\n2.17\n' "$rhighest" | sort -V | tail -1)" = "2.17" ] \
  || fail "the packed rig binary needs GLIBC_$rhighest, above the 2.17 floor"
ok "BatWingRig.fmu is $rsize bytes, stripped; highest GLIBC symbol version $rhighest (floor 2.17)"
rvalid=$(.venv/bin/fmpy validate "$work/BatWingRig.fmu" 2>&1 || true)
echo "$rvalid" | grep -q "No problems found" || { echo "$rvalid"; fail "fmpy validate of BatWingRig.fmu"; }
ok "fmpy validate finds no problem in BatWingRig.fmu"

root=${BATWING_DEBIAN11_ROOT:-/var/cache/batwing/debian11-root}
if [ ! -f "$root/.batwing-debian11" ]; then
  echo "fmu portable check: making the Debian 11 root $root (debootstrap, about two minutes)"
  command -v debootstrap >/dev/null || { apt-get update -qq && apt-get install -y -qq debootstrap; }
  rm -rf "$root.tmp" && mkdir -p "$(dirname "$root")"
  debootstrap --variant=minbase bullseye "$root.tmp" >"$work/debootstrap.log" 2>&1 \
    || { tail -20 "$work/debootstrap.log"; fail "debootstrap"; }
  rm -rf "$root" && mv "$root.tmp" "$root" && touch "$root/.batwing-debian11"
fi
glibc=$(chroot "$root" ldd --version | sed -n 1p)
case "$glibc" in *2.31*) ;; *) fail "the Debian 11 root has $glibc, not glibc 2.31" ;; esac

.venv/bin/python -m ziglang cc -target x86_64-linux-gnu.2.17 -O2 -o "$work/loader" fmu/tests/portable/loader.c
.venv/bin/python -m ziglang cc -target x86_64-linux-gnu.2.17 -O2 -o "$work/loader3" fmu/tests/portable/loader3.c
inside=/tmp/batwing-portable
rm -rf "$root$inside" && mkdir -p "$root$inside"
cp "$so" "$aso" "$so3" "$rso" "$work/loader" "$work/loader3" "$root$inside/"
# ld.so --list exits 0 even when a version is missing: read what it prints.
list=$(chroot "$root" /lib64/ld-linux-x86-64.so.2 --list "$inside/BatWing.so" 2>&1 || true)
if echo "$list" | grep -q "not found"; then echo "$list"; fail "missing symbols in the Debian 11 root"; fi
ok "ld.so of the Debian 11 root ($glibc) resolves every symbol of BatWing.so"
alist=$(chroot "$root" /lib64/ld-linux-x86-64.so.2 --list "$inside/BatWingAutopilot.so" 2>&1 || true)
if echo "$alist" | grep -q "not found"; then echo "$alist"; fail "missing symbols of BatWingAutopilot.so in the Debian 11 root"; fi
ok "ld.so of the Debian 11 root resolves every symbol of BatWingAutopilot.so"
list3=$(chroot "$root" /lib64/ld-linux-x86-64.so.2 --list "$inside/BatWing3.so" 2>&1 || true)
if echo "$list3" | grep -q "not found"; then echo "$list3"; fail "missing symbols of BatWing3.so in the Debian 11 root"; fi
ok "ld.so of the Debian 11 root resolves every symbol of BatWing3.so"
rlist=$(chroot "$root" /lib64/ld-linux-x86-64.so.2 --list "$inside/BatWingRig.so" 2>&1 || true)
if echo "$rlist" | grep -q "not found"; then echo "$rlist"; fail "missing symbols of BatWingRig.so in the Debian 11 root"; fi
ok "ld.so of the Debian 11 root resolves every symbol of BatWingRig.so"

args=$(python3 - "$work/modelDescription.xml" <<'PY'
import sys, xml.etree.ElementTree as ET
md = ET.parse(sys.argv[1]).getroot()
vr = {v.get("name"): v.get("valueReference") for v in md.iter("ScalarVariable")}
print(md.get("guid"), *(vr[n] for n in ["start_on_trim", "trim_fold", "frequency", "x", "cost_of_transport"]))
PY
)
# shellcheck disable=SC2086
there=$(chroot "$root" "$inside/loader" "$inside/BatWing.so" $args) || fail "the C host in the Debian 11 root: $there"
# shellcheck disable=SC2086
here=$("$work/loader" "$so" $args) || fail "the C host on this machine: $here"
python3 - "$there" "$here" <<'PY' || fail "Debian 11 and this machine disagree: $there / $here"
import sys
a, b = ([float(w) for w in s.replace(",", " ").split() if w[0].isdigit() or w[0] == "-"] for s in sys.argv[1:])
assert len(a) == 3 and all(abs(x - y) <= 1e-9 * max(abs(x), abs(y)) for x, y in zip(a, b)), (a, b)
PY
ok "one trimmed wingbeat in the Debian 11 root: $there (this machine: $here)"

args3=$(python3 - "$work/modelDescription3.xml" <<'PY'
import sys, xml.etree.ElementTree as ET
md = ET.parse(sys.argv[1]).getroot()
vr = {v.get("name"): v.get("valueReference") for v in md.find("ModelVariables")}
print(md.get("instantiationToken"), *(vr[n] for n in ["start_on_trim", "trim_fold", "frequency", "x", "cost_of_transport", "segments", "segment_lift"]))
PY
)
# shellcheck disable=SC2086
there3=$(chroot "$root" "$inside/loader3" "$inside/BatWing3.so" $args3) || fail "the FMI 3.0 C host in the Debian 11 root: $there3"
python3 - "$there3" "$here" <<'PY' || fail "BatWing3.so in the Debian 11 root and BatWing.so here disagree: $there3 / $here"
import sys
a, b = ([float(w) for w in s.replace(",", " ").split() if w[0].isdigit() or w[0] == "-"] for s in sys.argv[1:])
assert len(a) == 4 and all(abs(x - y) <= 1e-9 * max(abs(x), abs(y)) for x, y in zip(a[:3], b)), (a, b)
PY
ok "BatWing3.fmu flies the same trimmed wingbeat in the Debian 11 root through a C host of FMI 3.0: $there3"
echo "fmu portable check: $passed passed, 0 failed"
