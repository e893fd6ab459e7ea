#!/bin/sh
# Runs inside the VM (from /init): a whole HIL platoon on vcan0.
# channel-emulator + 5 vehicle-agents (vehicle 2 with --plant can) +
# can-gateway + ecu-emulator; vcan-probe records the run and checks that the
# HIL vehicle's speed came over CAN and that it keeps its gap.
set -u
D=21
S=/data/hil-short.textproto
HIL=2
fail() { echo "CHECK FAILED: $*"; for f in /tmp/*.log; do echo "--- $f"; tail -n 15 "$f"; done; exit 1; }

ip link add dev vcan0 type vcan || fail "ip link add vcan0"
ip link set vcan0 up || fail "vcan0 up"
export SPDLOG_LEVEL=info

ecu-emulator -i vcan0 --vehicle $HIL --scenario $S --tau 0.2 --feedback-period-ms 20 \
  > /tmp/ecu.log 2>&1 &
ECU=$!
can-gateway -i vcan0 --vehicle $HIL --domain $D --watchdog-ms 500 --max-age-ms 500 \
  > /tmp/gateway.log 2>&1 &
GW=$!
vcan-probe check-run --domain $D --scenario $S --hil $HIL --max-gap-error 1.0 --timeout-s 150 \
  > /tmp/check.log 2>&1 &
CHECK=$!
sleep 1
channel-emulator --scenario $S --domain $D --clock realtime > /tmp/emulator.log 2>&1 &
EMU=$!
AGENTS=""
for i in 0 1 2 3 4; do
  plant=model; [ $i = $HIL ] && plant=can
  vehicle-agent --scenario $S --id $i --domain $D --plant $plant --expect-recorders 1 \
    > /tmp/agent$i.log 2>&1 &
  AGENTS="$AGENTS $!"
done
rc_all=0
for p in $AGENTS; do wait $p || { echo "agent pid $p exited $?"; rc_all=1; }; done
wait $EMU || { echo "channel-emulator exited $?"; rc_all=1; }
# The platoon is done: the recorder gets 10 s to drain, not its whole timeout.
( sleep 10; kill $CHECK 2>/dev/null ) &
wait $CHECK; check_rc=$?
kill -TERM $GW $ECU; wait $GW; gw_rc=$?; wait $ECU; ecu_rc=$?
cat /tmp/check.log
grep -h 'final counters' /tmp/gateway.log /tmp/ecu.log
grep -h 'HIL plant' /tmp/agent$HIL.log
tail -n 3 /tmp/emulator.log
[ $rc_all = 0 ] || fail "a platoon process failed"
[ $check_rc = 0 ] || fail "vcan-probe check-run"
[ $gw_rc = 143 ] || fail "can-gateway exit $gw_rc"
[ $ecu_rc = 143 ] || fail "ecu-emulator exit $ecu_rc"
grep -Eq 'ecu-emulator final counters: commands ok=[1-9][0-9]{2,} ' /tmp/ecu.log \
  || fail "the ECU got fewer than 100 command frames"
grep -Eq 'bad_crc=0 bad_counter=0' /tmp/ecu.log || fail "the ECU dropped command frames"
echo "end-to-end HIL run passed"
