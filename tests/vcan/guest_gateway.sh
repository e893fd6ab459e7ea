#!/bin/sh
# Runs inside the VM (from /init): can-gateway on vcan0 against candump.
# 1. a DDS command stream -> frames (ids, values, counter, CRC), then the
#    watchdog, bad-CRC feedback frames rejected and counted, SIGTERM exit 143;
# 2. out-of-envelope commands clamped / rejected;
# 3. ip link set vcan0 down / up survived without a restart;
# 5. the gateway SIGKILLed mid-stream: silence on the bus, no stale repeat.
set -u
D=11
fail() { echo "CHECK FAILED: $*"; for f in /tmp/*.log; do echo "--- $f"; tail -n 20 "$f"; done; exit 1; }

ip link add dev vcan0 type vcan || fail "ip link add vcan0"
ip link set vcan0 up || fail "vcan0 up"
export SPDLOG_LEVEL=info

echo "== 1. command stream, watchdog, bad-CRC feedback"
candump -L vcan0 > /tmp/stream.candump 2>/tmp/candump1.err &
CD=$!
can-gateway -i vcan0 --vehicle 2 --domain $D --watchdog-ms 300 --safe-accel -1 \
  --stats-interval-ms 1000 > /tmp/gw-stream.log 2>&1 &
GW=$!
vcan-probe publish --domain $D --vehicle 2 --count 200 --period-ms 10 --pattern ramp || fail "publish"
sleep 1
# Feedback: 2 good frames and 3 with a bad CRC.
cansend vcan0 "$(vcan-probe feedback-frame --vehicle 2 --counter 0 --speed 20)"
cansend vcan0 "$(vcan-probe feedback-frame --vehicle 2 --counter 1 --speed 20.1)"
for c in 2 3 4; do cansend vcan0 "$(vcan-probe feedback-frame --vehicle 2 --counter $c --bad-crc)"; done
sleep 0.5
kill -TERM $GW; wait $GW; rc=$?
[ "$rc" = 143 ] || fail "can-gateway exit code $rc after SIGTERM (expected 143)"
kill $CD; wait $CD 2>/dev/null
echo "frames logged: $(wc -l < /tmp/stream.candump)"
vcan-probe check-stream --log /tmp/stream.candump --vehicle 2 --count 200 --watchdog-ms 300 \
  --tolerance-ms 250 --safe-accel -1 --expect-fb-rejected 3 || fail "check-stream"
grep -q 'final counters: sent=[0-9]* dropped=0 rejected=3 ' /tmp/gw-stream.log || fail "final counters line"
grep -q 'feedback ok=2 bad_crc=3' /tmp/gw-stream.log || fail "feedback counters (ok=2 bad_crc=3)"
grep 'final counters' /tmp/gw-stream.log

echo "== 2. envelope"
candump -L vcan0 > /tmp/envelope.candump 2>/dev/null &
CD=$!
can-gateway -i vcan0 --vehicle 2 --domain $D --min-accel -6 --max-accel 3 --max-jerk 20 \
  --watchdog-ms 1000 > /tmp/gw-envelope.log 2>&1 &
GW=$!
vcan-probe publish --domain $D --vehicle 2 --period-ms 20 --pattern envelope || fail "publish envelope"
sleep 0.3
kill -INT $GW; wait $GW; rc=$?
[ "$rc" = 130 ] || fail "can-gateway exit code $rc after SIGINT (expected 130)"
kill $CD; wait $CD 2>/dev/null
vcan-probe check-envelope --log /tmp/envelope.candump --vehicle 2 --min-accel -6 --max-accel 3 \
  --max-jerk 20 --period-ms 20 || fail "check-envelope"
grep -q 'nonfinite=2 invalid=1 stale=0 out_of_order=1' /tmp/gw-envelope.log || fail "envelope counters"
grep 'final counters' /tmp/gw-envelope.log

echo "== 3. interface down and up"
candump -D -L vcan0 > /tmp/downup.candump 2>/tmp/candump3.err &
CD=$!
can-gateway -i vcan0 --vehicle 2 --domain $D --watchdog-ms 2000 > /tmp/gw-downup.log 2>&1 &
GW=$!
vcan-probe publish --domain $D --vehicle 2 --count 300 --period-ms 10 --pattern ramp > /tmp/pub3.log 2>&1 &
PUB=$!
sleep 2.2
ip link set vcan0 down || fail "link down"
sleep 0.5
ip link set vcan0 up || fail "link up"
wait $PUB || fail "publish across down/up"
sleep 0.3
kill -0 $GW || fail "can-gateway died across down/up"
kill -TERM $GW; wait $GW; rc=$?
[ "$rc" = 143 ] || fail "can-gateway exit code $rc"
kill $CD; wait $CD 2>/dev/null
vcan-probe check-downup --log /tmp/downup.candump --vehicle 2 --count 300 --min-gap 20 \
  || fail "check-downup"
grep -q 'interface down (ENETDOWN)' /tmp/gw-downup.log || fail "no ENETDOWN logged"
grep -q 'interface up again' /tmp/gw-downup.log || fail "no recovery logged"
grep -Eq 'final counters: sent=[0-9]+ dropped=[1-9]' /tmp/gw-downup.log || fail "no dropped frames counted"
grep 'final counters' /tmp/gw-downup.log

echo "== 4. CAN FD option"
ip link set vcan0 down && ip link set vcan0 mtu 72 && ip link set vcan0 up || fail "vcan0 mtu 72"
candump -L vcan0 > /tmp/fd.candump 2>/dev/null &
CD=$!
can-gateway -i vcan0 --fd --vehicle 3 --domain $D --watchdog-ms 300 > /tmp/gw-fd.log 2>&1 &
GW=$!
vcan-probe publish --domain $D --vehicle 3 --count 50 --period-ms 10 --pattern ramp || fail "publish fd"
sleep 0.8
kill -TERM $GW; wait $GW; rc=$?
[ "$rc" = 143 ] || fail "can-gateway --fd exit code $rc"
kill $CD; wait $CD 2>/dev/null
vcan-probe check-stream --log /tmp/fd.candump --vehicle 3 --count 50 --watchdog-ms 300 \
  --tolerance-ms 250 --fd || fail "check-stream --fd"
echo "== 5. gateway killed"
candump -L vcan0 > /tmp/killed.candump 2>/dev/null &
CD=$!
can-gateway -i vcan0 --vehicle 4 --domain $D --watchdog-ms 300 > /tmp/gw-killed.log 2>&1 &
GW=$!
vcan-probe publish --domain $D --vehicle 4 --count 250 --period-ms 10 --pattern ramp \
  > /tmp/pub5.log 2>&1 &
PUB=$!
sleep 1.5
kill -KILL $GW; wait $GW 2>/dev/null
T=$(vcan-probe now)  # after the kill: any gateway frame later than this would be a ghost
wait $PUB || fail "publish with a killed gateway"
sleep 0.5
kill $CD; wait $CD 2>/dev/null
vcan-probe check-killed --log /tmp/killed.candump --vehicle 4 --killed-at "$T" \
  || fail "check-killed"
grep -h 'latency' /tmp/gw-stream.log | tail -1
echo "all gateway checks passed"
