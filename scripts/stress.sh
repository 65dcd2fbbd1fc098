#!/usr/bin/env bash
# Watchdog stress figures: the virtual rig and `bridge run` under synthetic CPU load
# (stress-ng, two workers per core), at the rig's default 100 ms watchdog.
#
#   scripts/stress.sh [FLIGHTS [SECONDS [TRIALS]]]     (defaults 10 30 5)
#
# 1. FLIGHTS flights of SECONDS each: counts the rig's watchdog trips (every one is false:
#    the bridge is healthy and sends a heartbeat every 25 ms) and the bridge's exit codes.
# 2. TRIALS times: a flying bridge is frozen with SIGSTOP and an outside subscriber
#    (`batwing tail --json`) times, on the wall clock from the SIGSTOP, the first sample
#    with the watchdog-tripped flag (the rig disarmed) and the first with the crank
#    stopped; the rig's own time from the last heartbeat to the stopped crank is also shown
#    (target: the motor stopped within 200 ms).
# Prints both tables and the load average. Installs stress-ng (Debian) if it is missing.
# A long load: it runs `nice -n 10` and takes about FLIGHTS × (SECONDS + 5) s + TRIALS × 10 s.
set -euo pipefail

FLIGHTS=${1:-10}
SECONDS_PER_FLIGHT=${2:-30}
TRIALS=${3:-5}
ROOT=$(cd "$(dirname "$0")/.." && pwd)
cd "$ROOT"

if ! command -v stress-ng >/dev/null; then
    SUDO=$([ "$(id -u)" = 0 ] || echo sudo)
    $SUDO apt-get install -y stress-ng >/dev/null 2>&1 ||
        { $SUDO apt-get update >/dev/null && $SUDO apt-get install -y stress-ng >/dev/null; }
fi
nice -n 10 cargo build --release --bin batwing >/dev/null 2>&1 || cargo build --release --bin batwing
BIN="$ROOT/target/release/batwing"
WORK=$(mktemp -d)
WORKERS=$(($(nproc) * 2))
BASE_PORT=$((30000 + ($$ % 500) * 20))
# The rig's and the bridge's logs of every flight that ended early are kept here.
KEEP=${STRESS_LOGS:-/tmp/batwing-stress-$$}

PIDS=()
cleanup() {
    for p in "${PIDS[@]}"; do kill "$p" 2>/dev/null || true; done
    wait 2>/dev/null || true
    rm -rf "$WORK"
}
trap cleanup EXIT

load() { cut -d' ' -f1-3 /proc/loadavg; }

echo "load before stress-ng: $(load) ($(nproc) cores)"
nice -n 10 stress-ng --cpu "$WORKERS" --quiet &
PIDS+=($!)
sleep 5
echo "stress-ng --cpu $WORKERS running; load: $(load)"
echo
echo "| flight | s | rig watchdog trips | rig schedule resets | bridge exit | bridge says | load (1 min) |"
echo "|---|---|---|---|---|---|---|"
TOTAL_TRIPS=0
ENDED=0
for i in $(seq 1 "$FLIGHTS"); do
    port=$((BASE_PORT + i))
    id="stress$i"
    nice -n 10 "$BIN" rig sim --id "$id" --port "$port" --duration $((SECONDS_PER_FLIGHT + 20)) \
        2>"$WORK/rig$i.log" &
    rig=$!
    PIDS+=("$rig")
    set +e
    nice -n 10 "$BIN" bridge run --id "$id" --port "$port" --duration "$SECONDS_PER_FLIGHT" \
        --json >"$WORK/bridge$i.json" 2>"$WORK/bridge$i.log"
    rc=$?
    set -e
    kill -INT "$rig" 2>/dev/null || true
    wait "$rig" 2>/dev/null || true
    trips=$(sed -n 's/.*rig stopped: .*"watchdog_trips":\([0-9]*\).*/\1/p' "$WORK/rig$i.log")
    resets=$(sed -n 's/.*rig stopped: .*"schedule_resets":\([0-9]*\).*/\1/p' "$WORK/rig$i.log")
    says=$(grep -o 'batwing: error: .*' "$WORK/bridge$i.log" | head -1 | cut -c17-90 || true)
    TOTAL_TRIPS=$((TOTAL_TRIPS + ${trips:-0}))
    if [ "$rc" != 0 ]; then
        ENDED=$((ENDED + 1))
        mkdir -p "$KEEP"
        cp "$WORK/rig$i.log" "$WORK/bridge$i.log" "$KEEP/"
    fi
    echo "| $i | $SECONDS_PER_FLIGHT | ${trips:-?} | ${resets:-?} | $rc | ${says:-completed} | $(load | cut -d' ' -f1) |"
done
echo
echo "false watchdog trips: $TOTAL_TRIPS in $FLIGHTS × $SECONDS_PER_FLIGHT s; flights ended early: $ENDED"
[ "$ENDED" = 0 ] || echo "logs of the flights that ended early: $KEEP"
echo

export BIN WORK TRIALS BASE_PORT
python3 - <<'EOF'
import json, os, signal, subprocess, time

BIN, TRIALS, BASE = os.environ["BIN"], int(os.environ["TRIALS"]), int(os.environ["BASE_PORT"])
print("| trial | tripped flag seen, ms after SIGSTOP | crank 0 seen, ms after SIGSTOP | rig: last heartbeat → crank 0, ms |")
print("|---|---|---|---|")
worst = 0.0
for k in range(TRIALS):
    port, rig_id = BASE + 15 + k % 5, f"frozen{k}"
    quiet = dict(stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    nice = ["nice", "-n", "10"]
    rig = subprocess.Popen(nice + [BIN, "rig", "sim", "--id", rig_id, "--port", str(port)], **quiet)
    tail = subprocess.Popen([BIN, "tail", "--json", "--id", rig_id, "--port", str(port)],
                            stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
    time.sleep(1.0)
    bridge = subprocess.Popen(nice + [BIN, "bridge", "run", "--id", rig_id, "--port", str(port),
                                      "--duration", "60"], **quiet)
    try:
        flying_since = None
        for line in tail.stdout:
            m = json.loads(line)
            t = m["message"]
            if m["type"] == "telemetry" and t["running"] and t["crank_hz"] > 5:
                flying_since = flying_since or time.monotonic()
                if time.monotonic() - flying_since > 1.0:
                    break
        os.kill(bridge.pid, signal.SIGSTOP)
        t0 = time.monotonic()
        tripped = crank0 = None
        last_contact = None
        for line in tail.stdout:
            now = time.monotonic()
            m = json.loads(line)
            t = m["message"]
            if m["type"] == "status":
                if t["watchdog_trips"] >= 1:
                    last_contact = t["last_contact_ns"]
                continue
            if m["type"] != "telemetry":
                continue
            if tripped is None and (t["watchdog_tripped"] or not t["armed"]):
                tripped = (now - t0) * 1e3
            if crank0 is None and t["crank_hz"] == 0.0:
                crank0, crank0_rig_ns = (now - t0) * 1e3, t["rig_time_ns"]
            if tripped is not None and crank0 is not None and last_contact is not None:
                break
        rig_ms = (crank0_rig_ns - last_contact) / 1e6
        worst = max(worst, crank0)
        print(f"| {k + 1} | {tripped:.0f} | {crank0:.0f} | {rig_ms:.0f} |")
    finally:
        for p in (bridge, tail, rig):
            try:
                os.kill(p.pid, signal.SIGCONT)
            except ProcessLookupError:
                pass
            p.kill()
            p.wait()
print(f"\nworst SIGSTOP → crank 0 seen by the outside subscriber: {worst:.0f} ms (target ≤ 200 ms)")
EOF
echo
echo "load at the end: $(load)"
