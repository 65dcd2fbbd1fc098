#!/usr/bin/env bash
# Mutation testing of the physics, FMU and protocol code with cargo-mutants: the measure of
# how much of their behaviour the tests pin (docs/testing.md has the scores and the survivors).
# Not part of CI: a run takes hours on two cores (every model mutant runs the atlas tests).
#
# usage: scripts/mutants.sh [FILE_KEY...]      run the sample of each named file (default: all)
#        scripts/mutants.sh --again FILE_KEY   re-run only the mutants the BASE run missed,
#                                              with today's tests (to out/mutants/<key>-after/)
#        scripts/mutants.sh --table            print the before/after table (markdown)
#
# With BASE=<commit> in the environment only the test files that existed at that commit run
# (BASE=a1181d8 gives the "before" measurement of docs/testing.md) and the results go to
# out/mutants/<key>-base/ instead.
#
# FILE_KEY is one of the keys of FILES below. cargo-mutants writes to out/mutants/<key>/mutants.out/
# (outcomes.json, caught.txt, missed.txt, timeout.txt, unviable.txt); the four lists are copied
# to mutants/<key>/ (…-base/, …-after/), which the repo keeps: --table reads them.
#
# Each file is sampled with `--shard 0/N --sharding round-robin`: every N-th mutant in source
# order, spread over the whole file. N = 1 tests every mutant.
#
# The mutants are applied in place (the source tree is edited and restored by cargo-mutants), so
# do not edit the tree while this runs; `git status` afterwards must show no change in src/.
# Builds use the release profile, as the tests do, with incremental compilation switched on for
# the workspace crates so that one mutant rebuilds in seconds.
set -euo pipefail
cd "$(dirname "$0")/.."

command -v cargo-mutants >/dev/null || cargo install --locked cargo-mutants

# key = package | file | N (sample every N-th mutant) | test targets (cargo test args)
declare -A FILES=(
  [power]="batwing-model|model/src/power.rs|1|MODEL"
  [params]="batwing-model|model/src/params.rs|3|MODEL"
  [trim]="batwing-model|model/src/trim.rs|8|MODEL"
  [shooting]="batwing-model|model/src/shooting.rs|8|MODEL"
  [atlas]="batwing-model|model/src/atlas.rs|8|MODEL"
  [kinematics]="batwing-model|model/src/kinematics.rs|16|MODEL"
  [aero]="batwing-model|model/src/aero.rs|12|MODEL"
  [dynamics]="batwing-model|model/src/dynamics.rs|32|MODEL"
  [sim]="batwing-fmu|fmu/src/sim.rs|16|FMU"
  [wingbeat]="batwing-fmu|fmu/src/wingbeat.rs|4|FMU"
  [instance]="batwing-fmi|fmi/src/fmi2/instance.rs|16|FMI"
  [protocol]="batwing-protocol|protocol/src/lib.rs|1|PROTOCOL"
  [safety]="batwing-protocol|protocol/src/safety.rs|1|PROTOCOL"
)
# Test timeout per mutant, s: a few times the unmutated run (the model's tests with its
# atlas tests about 1–2 min, FMU ~1 min, protocol a few s).
declare -A TIMEOUT=([MODEL]=300 [FMU]=180 [FMI]=120 [PROTOCOL]=60)
ORDER=(protocol safety power params trim shooting atlas kinematics aero dynamics sim wingbeat instance)

# The test targets built and run against each mutant (passed to both the build and the test
# invocation, so that nothing else is linked per mutant): the crate's unit tests and every
# one of its integration tests, model/tests/atlas.rs included (the 27-case sweep and the
# branch atlas: it alone catches a flyable check switched off, a Floquet product taken in
# the wrong order and a shooting interval left out).
test_args() {
  local set=$1 dir args=(--lib)
  case $set in
    MODEL) dir=model/tests ;;
    FMU) dir=fmu/tests ;;
    FMI) dir=fmi/tests ;;
    PROTOCOL) dir=protocol/tests ;;
  esac
  if [[ -d $dir ]]; then
    for f in "$dir"/*.rs; do
      local name
      name=$(basename "$f" .rs)
      # BASE=<commit>: only the test files that existed there (the "before" measurement).
      if [[ -n ${BASE:-} ]] && ! git cat-file -e "$BASE:$f" 2>/dev/null; then continue; fi
      args+=(--test "$name")
    done
  fi
  for a in "${args[@]}"; do printf -- '--cargo-arg=%s\n' "$a"; done
}

run() {
  local key=$1 again=${2:-}
  IFS='|' read -r pkg file shard set <<<"${FILES[$key]}"
  local out=out/mutants/$key${BASE:+-base}
  local extra=()
  if [[ -n $again ]]; then
    # The mutants the "before" run (BASE=...) missed, against every test file of today.
    local missed=mutants/$key-base/missed.txt
    [[ -s $missed ]] || { echo "$key: nothing missed before"; return; }
    # The missed mutants' names, as one anchored regular expression.
    local re
    re=$(sed -e 's/[][\.*^$()+?{}|]/\\&/g' -e 's/^/^/' -e 's/$/$/' "$missed" | paste -sd'|')
    out=out/mutants/$key-after
    extra=(--re "$re")
  else
    extra=(--shard "0/$shard" --sharding round-robin)
  fi
  mkdir -p "$out"
  mapfile -t targs < <(test_args "$set")
  local what="1 mutant in $shard"
  [[ -n $again ]] && what="the missed ones again"
  echo "== $key: $file (package $pkg, $what)"
  CARGO_PROFILE_RELEASE_INCREMENTAL=true nice -n 15 cargo mutants --in-place -p "$pkg" \
    -f "$file" "${extra[@]}" --profile release --baseline skip \
    --timeout "${TIMEOUT[$set]}" --build-timeout 600 --no-shuffle -o "$out" "${targs[@]}" || true
  # The outcome lists are kept in the repo (mutants/<key>[-base|-after]/), so that the
  # table of docs/testing.md can be rebuilt from them with --table.
  local kept=mutants/${out#out/mutants/}
  mkdir -p "$kept"
  for kind in caught missed timeout unviable; do
    cp "$out/mutants.out/$kind.txt" "$kept/$kind.txt" 2>/dev/null || : >"$kept/$kind.txt"
    printf "%s %s: %s\n" "$key" "$kind" "$(count "$kept/$kind.txt")"
  done
}

count() { { cat "$1" 2>/dev/null || true; } | wc -l; }

# The before/after table of docs/testing.md from the kept lists in mutants/: caught/missed/timeout/unviable
# of the BASE run, and after the --again run (its caught ones move from missed to caught).
table() {
  echo "| file | tested (sample) | before: caught / missed / timeout / unviable | score | after: caught / missed / timeout | score |"
  echo "|---|---|---|---|---|---|"
  local key
  for key in "${ORDER[@]}"; do
    local b=mutants/$key-base a=mutants/$key-after
    [[ -d $b ]] || continue
    local c m t u n ac am at
    c=$(count "$b/caught.txt"); m=$(count "$b/missed.txt")
    t=$(count "$b/timeout.txt"); u=$(count "$b/unviable.txt")
    n=$((c + m + t + u))
    ac=$c; am=$m; at=$t
    if [[ -d $a ]]; then
      # Only the before run's missed ones count (the regular expression may match more).
      local again_of
      again_of() { { grep -Fxf "$b/missed.txt" "$a/$1.txt" 2>/dev/null || true; } | wc -l; }
      ac=$((c + $(again_of caught))); am=$(again_of missed)
      at=$((t + $(again_of timeout)))
    fi
    IFS='|' read -r _ file shard _ <<<"${FILES[$key]}"
    # Score: caught / (caught + missed + timeout); unviable mutants (they do not build) are
    # no test of the tests.
    printf '| %s | %s (1 in %s) | %s / %s / %s / %s | %s %% | %s / %s / %s | %s %% |\n' \
      "$file" "$n" "$shard" "$c" "$m" "$t" "$u" \
      "$(( (c + m + t) > 0 ? 100 * c / (c + m + t) : 100 ))" "$ac" "$am" "$at" \
      "$(( (ac + am + at) > 0 ? 100 * ac / (ac + am + at) : 100 ))"
  done
}

if [[ ${1:-} == --table ]]; then
  table
  exit
elif [[ ${1:-} == --again ]]; then
  shift
  for key in "$@"; do run "$key" again; done
else
  keys=("$@")
  [[ ${#keys[@]} -gt 0 ]] || keys=("${ORDER[@]}")
  for key in "${keys[@]}"; do run "$key"; done
fi
git diff --quiet -- '*/src/*' || echo "WARNING: a src file differs from git; check git diff" >&2
