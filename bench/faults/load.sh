#!/usr/bin/env bash
# Load (issue 7, faults): a platoon of 100 real processes on the realtime
# clock. Reports the emulator's tick jitter (how late each 100 ms tick was
# served: p50/p99/max), unmodeled losses, deliveries per second and the
# start-up time; --check makes it a test (no unmodeled loss, nobody absent,
# exact accounting).
#
#   bench/faults/load.sh --bin-dir DIR [--scenario FILE] [--domain D] [--check]
#
# Default scenario: load-100.textproto here (60 s). The processes run in a
# network namespace of their own with multicast discovery on its private
# loopback (multicast-lo.xml): unicast discovery of 100 participants takes
# longer than the 30 s the processes wait by default. They are started as
# docker compose does (`platoon record` records) so the discovery wait can be
# raised for this size. Needs root (ip netns).
set -uo pipefail
here=$(cd "$(dirname "$0")" && pwd)
bin="" scenario=$here/load-100.textproto domain=209 check=0
while [[ $# -gt 0 ]]; do
  case $1 in
    --bin-dir) bin=$2; shift 2 ;;
    --scenario) scenario=$2; shift 2 ;;
    --domain) domain=$2; shift 2 ;;
    --check) check=1; shift ;;
    *) echo "usage: $0 --bin-dir DIR [--scenario FILE] [--domain D] [--check]" >&2; exit 2 ;;
  esac
done
[[ -x $bin/channel-emulator ]] || { echo "load.sh: --bin-dir: no channel-emulator in '$bin'" >&2; exit 2; }
ns=platoon-load-$$
out=$(mktemp -d /tmp/platoon-load.XXXXXX)
xml=$here/multicast-lo.xml
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null; done
  wait 2>/dev/null
  ip netns del "$ns" 2>/dev/null
}
trap cleanup EXIT
ip netns add "$ns" || { echo "load.sh: cannot make a network namespace (root?)" >&2; exit 1; }
ip netns exec "$ns" ip link set lo up
ip netns exec "$ns" ip link set lo multicast on
run() { ip netns exec "$ns" "$@"; }
# As `platoon run` does for realtime runs, ahead of whatever else the host
# runs; the emulator (the clock) ahead of the agents. Best effort.
nice_emulator=(nice -n -15) nice_agent=(nice -n -10)
nice -n -1 true 2>/dev/null || { nice_emulator=(); nice_agent=(); }
vehicles=$(sed -n 's/^vehicles: *\([0-9]*\).*/\1/p' "$scenario")
wait_ms=300000
run "$bin/platoon" record "$scenario" --out "$out/out" --domain "$domain" --dds-config "$xml" \
  --timeout 900 >"$out/record.log" 2>&1 &
record=$!
run "${nice_emulator[@]}" "$bin/channel-emulator" --scenario "$scenario" --domain "$domain" --dds-config "$xml" \
  --expect-recorders 1 --discovery-timeout-ms $wait_ms >"$out/emulator.log" 2>&1 &
pids+=($!)
for ((i = 0; i < vehicles; i++)); do
  run "${nice_agent[@]}" "$bin/vehicle-agent" --scenario "$scenario" --id $i --domain "$domain" --dds-config "$xml" \
    --expect-recorders 1 --discovery-timeout-ms $wait_ms --frame-timeout-ms $wait_ms \
    >"$out/agent-$i.log" 2>&1 &
  pids+=($!)
done
failed=0
for p in "${pids[@]}"; do wait "$p" || failed=$((failed + 1)); done
pids=()
wait $record; record_rc=$?
grep -ho 'tick jitter .*' "$out/emulator.log"
grep -ho 'finished: .*' "$out/emulator.log"
s=$out/out/summary.json
if [[ -f $s ]]; then
  jq -r '"vehicles \(.vehicles), comm links \(.comm_links), \(.steps) steps, start-up \(.startup_seconds * 10 | round / 10) s",
         "tx \(.tx) (\(.tx / .sim_seconds | round) per s), delivered \(.delivered) (\(.delivered / .sim_seconds | round) per s), unmodeled \(.unmodeled_loss), absent \(.absent), own-clock steps \(.own_clock_steps)"' "$s"
fi
echo "logs and results in $out"
[[ $check = 1 ]] || exit 0
ok=1
[[ $failed = 0 ]] || { echo "CHECK FAILED: $failed processes exited non-zero"; ok=0; }
[[ $record_rc = 0 && -f $s ]] || { echo "CHECK FAILED: platoon record exit $record_rc"; tail -n 5 "$out/record.log"; ok=0; }
if [[ -f $s ]]; then
  jq -e '.unmodeled_loss == 0' "$s" >/dev/null || { echo "CHECK FAILED: unmodeled loss $(jq .unmodeled_loss "$s")"; ok=0; }
  jq -e '.absent == 0' "$s" >/dev/null || { echo "CHECK FAILED: absent $(jq .absent "$s")"; ok=0; }
  jq -e '.tx == .delivered + .erased + .unmodeled_loss + .absent' "$s" >/dev/null \
    || { echo "CHECK FAILED: accounting"; ok=0; }
fi
[[ $ok = 1 ]] && { echo "load check passed"; rm -rf "$out"; exit 0; }
exit 1
