#!/usr/bin/env bash
# Load (issue 7, 14): a platoon of 100 real processes on the realtime clock,
# started by `platoon run` with its default configuration (what a user gets),
# in a network namespace of its own so that the loopback traffic counted is
# the run's alone. Reports, per try: start-up, the discovery traffic (packets
# and bytes on the namespace's loopback until the first step), the
# emulator's tick jitter (how late each 100 ms tick was served), unmodeled
# losses, absent and own-clock steps, and CPU, wakeups, RSS and scheduling
# (SCHED_FIFO threads, highest nice) per process
# (DIR/processes.json of the run); --check makes each try a pass/fail check
# (no unmodeled loss, nobody absent, exact accounting, no own-clock step).
#
#   bench/faults/load.sh --bin-dir DIR [--scenario FILE] [--domain D] [--check] [--tries N]
#                        [--keep DIR]
#
# Default scenario: load-100.textproto here (60 s). Needs root (ip netns).
# Exit 0 when every try passed (or without --check), 1 otherwise.
set -uo pipefail
here=$(cd "$(dirname "$0")" && pwd)
bin="" scenario=$here/load-100.textproto domain=209 check=0 tries=1 keep=""
while [[ $# -gt 0 ]]; do
  case $1 in
    --bin-dir) bin=$2; shift 2 ;;
    --scenario) scenario=$2; shift 2 ;;
    --domain) domain=$2; shift 2 ;;
    --check) check=1; shift ;;
    --tries) tries=$2; shift 2 ;;
    --keep) keep=$2; shift 2 ;;
    *) echo "usage: $0 --bin-dir DIR [--scenario FILE] [--domain D] [--check] [--tries N] [--keep DIR]" >&2; exit 2 ;;
  esac
done
[[ -x $bin/platoon ]] || { echo "load.sh: --bin-dir: no platoon in '$bin'" >&2; exit 2; }
[[ $tries =~ ^[1-9][0-9]*$ ]] || { echo "load.sh: --tries must be a positive number, got '$tries'" >&2; exit 2; }
command -v jq >/dev/null || { echo "load.sh: needs jq (scripts/debian-packages.txt)" >&2; exit 2; }
ns=platoon-load-$$
if [[ -n $keep ]]; then mkdir -p "$keep" && work=$(cd "$keep" && pwd) || exit 2; else work=$(mktemp -d /tmp/platoon-load.XXXXXX); fi
sampler=""
cleanup() {
  [[ -n $sampler ]] && kill "$sampler" 2>/dev/null
  ip netns pids "$ns" 2>/dev/null | xargs -r kill 2>/dev/null
  wait 2>/dev/null
  ip netns del "$ns" 2>/dev/null
  [[ -z $keep ]] && rm -rf "$work"
}
trap cleanup EXIT
ip netns add "$ns" || { echo "load.sh: cannot make a network namespace (root?)" >&2; exit 1; }
ip netns exec "$ns" ip link set lo up
lo=/sys/class/net/lo/statistics
# The namespace's UDP counters (Udp: line of /proc/net/snmp, which is per
# namespace): a datagram dropped for a full socket buffer is a DDS sample
# that waits for a heartbeat, a NACK and a retransmission.
udp_counters() { ip netns exec "$ns" awk '/^Udp:/ && n++ {print $2, $3, $4, $5, $6}' /proc/net/snmp; }
echo "load.sh: $(basename "$scenario"), $tries tries, $(date -u +%Y-%m-%dT%H:%MZ), $(nproc) cores, load average $(cut -d' ' -f1-3 /proc/loadavg)"
passed=0
for ((t = 1; t <= tries; t++)); do
  out=$work/try-$t
  mkdir -p "$out"
  # The namespace's loopback counters every 100 ms, seconds since launch.
  start=$(date +%s.%N)
  ( while :; do
      echo "$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN{print b-a}') $(ip netns exec "$ns" cat $lo/tx_packets $lo/tx_bytes | paste -sd' ')"
      sleep 0.1
    done ) >"$out/lo.txt" 2>/dev/null &
  sampler=$!
  udp_before=$(udp_counters)
  ip netns exec "$ns" "$bin/platoon" run "$scenario" --out "$out/run" --domain "$domain" --no-progress \
    >"$out/platoon.log" 2>&1
  rc=$?
  kill "$sampler" 2>/dev/null; wait "$sampler" 2>/dev/null; sampler=""
  udp_after=$(udp_counters)
  s=$out/run/summary.json p=$out/run/processes.json
  echo "--- try $t/$tries: platoon run exit $rc (load average $(cut -d' ' -f1-3 /proc/loadavg))"
  grep -ho 'tick jitter .*' "$out/run/logs/channel-emulator.log" 2>/dev/null
  read -r in0 noport0 err0 out0 buf0 <<<"$udp_before"
  read -r in1 noport1 err1 out1 buf1 <<<"$udp_after"
  echo "UDP datagrams sent $((out1 - out0)), received $((in1 - in0)), dropped on receive $((err1 - err0)) (socket buffer full $((buf1 - buf0))), to no socket $((noport1 - noport0))"
  if [[ -f $s ]]; then
    su=$(jq .startup_seconds "$s")
    awk -v su="$su" '$1 <= su {p=$2; b=$3} NR==1 {p0=$2; b0=$3} END {printf "discovery traffic (until the first step): %d packets, %.1f MB on loopback\n", p-p0, (b-b0)/1e6}' "$out/lo.txt"
    jq -r '"vehicles \(.vehicles), comm links \(.comm_links), \(.steps) steps, start-up \(.startup_seconds * 10 | round / 10) s",
           "tx \(.tx) (\(.tx / .sim_seconds | round) per s), delivered \(.delivered), unmodeled \(.unmodeled_loss), absent \(.absent), own-clock steps \(.own_clock_steps)"' "$s"
  fi
  if [[ -f $p ]]; then
    jq -r '
      def per(name): map(select(.name | startswith(name)));
      def mean(f): map(f | select(. != null)) | if length > 0 then add / length else 0 end;
      def row($what; xs): "\($what): CPU \(xs | mean(.stepping.cpu_ms_per_step) * 100 | round / 100) ms/step, wakeups \(xs | mean(.stepping.wakeups_per_step) * 10 | round / 10)/step, RSS start \(xs | mean(.at_start.rss_mb) * 10 | round / 10) MB end \(xs | mean(.at_end.rss_mb) * 10 | round / 10) MB peak \(xs | map(.total.rss_mb // 0) | max * 10 | round / 10) MB, SCHED_FIFO threads \(xs | map(.at_start.fifo_threads // 0) | max), highest nice \(xs | map(.at_start.highest_nice // 0) | max)";
      row("emulator"; per("channel-emulator")), row("recorder"; per("platoon")), row("agents (mean)"; per("vehicle-agent"))' "$p"
  fi
  ok=1
  if [[ $check = 1 ]]; then
    [[ $rc = 0 && -f $s ]] || { echo "CHECK FAILED: platoon run exit $rc"; tail -n 5 "$out/platoon.log"; ok=0; }
    if [[ -f $s ]]; then
      jq -e '.unmodeled_loss == 0' "$s" >/dev/null || { echo "CHECK FAILED: unmodeled loss $(jq .unmodeled_loss "$s")"; ok=0; }
      jq -e '.absent == 0' "$s" >/dev/null || { echo "CHECK FAILED: absent $(jq .absent "$s")"; ok=0; }
      jq -e '.own_clock_steps == 0' "$s" >/dev/null || { echo "CHECK FAILED: own-clock steps $(jq .own_clock_steps "$s")"; ok=0; }
      jq -e '.tx == .delivered + .erased + .unmodeled_loss + .absent' "$s" >/dev/null \
        || { echo "CHECK FAILED: accounting"; ok=0; }
    fi
    [[ $ok = 1 ]] && echo "load check passed"
  fi
  [[ $ok = 1 ]] && passed=$((passed + 1))
done
echo "logs and results in $work$([[ -z $keep ]] && echo ' (removed on exit; --keep DIR keeps them)')"
[[ $check = 1 ]] || exit 0
echo "load check held in $passed of $tries tries"
[[ $passed = "$tries" ]]
