#!/bin/sh
# platoon-entrypoint: prepares what every process of the compose platoon
# reads, then runs the command (exec, so signals reach it directly).
#
#  - /tmp/platoon/cyclonedds.xml: docker/cyclonedds.xml.in rendered by
#    render-dds-config.sh for PLATOON_DDS_INTERFACE (default eth0) and
#    PLATOON_DDS_PEERS (blank-separated addresses). Not written when
#    PLATOON_DDS_PEERS is empty (e.g. `docker run IMAGE platoon simulate`).
#  - /tmp/platoon/scenario.textproto: PLATOON_SCENARIO (default
#    scenarios/worst.textproto, relative to /opt/platoon) with its relative
#    profile_file/trace_file paths made absolute, and, when PLATOON_PROFILE
#    names a loss profile, one more `schedule` entry that puts every link on
#    that profile from step 0 to the end. Every container derives the same
#    file from the same variables, so all processes run the same scenario.
set -eu
cd "${PLATOON_HOME:-/opt/platoon}"
out=/tmp/platoon
mkdir -p "$out"
die() { echo "platoon-entrypoint: $*" >&2; exit 2; }

if [ -n "${PLATOON_DDS_PEERS:-}" ]; then
  render-dds-config.sh --interface "${PLATOON_DDS_INTERFACE:-eth0}" \
    --peers "$PLATOON_DDS_PEERS" > "$out/cyclonedds.xml.new" || die "cannot render the DDS configuration"
  mv "$out/cyclonedds.xml.new" "$out/cyclonedds.xml"
fi

scenario=${PLATOON_SCENARIO:-scenarios/worst.textproto}
[ -f "$scenario" ] || die "PLATOON_SCENARIO=$scenario: no such file in /opt/platoon (mount yours, e.g. -v \$PWD/my.textproto:/opt/platoon/scenarios/my.textproto)"
dir=$(cd "$(dirname "$scenario")" && pwd)
sed -E "s#((profile_file|trace_file)[[:space:]]*:[[:space:]]*\")([^/\"][^\"]*)\"#\\1$dir/\\3\"#g" \
  "$scenario" > "$out/scenario.textproto.new"
if [ -n "${PLATOON_PROFILE:-}" ]; then
  profile=$PLATOON_PROFILE
  [ -f "$profile" ] || die "PLATOON_PROFILE=$profile: no such file in /opt/platoon"
  profile=$(cd "$(dirname "$profile")" && pwd)/$(basename "$profile")
  cat >> "$out/scenario.textproto.new" <<SCHEDULE

# platoon-entrypoint: PLATOON_PROFILE=$PLATOON_PROFILE on every link, whole run.
schedule {
  from_s: 0
  channel { ipg_markov { profile_file: "$profile" } }
}
SCHEDULE
fi
mv "$out/scenario.textproto.new" "$out/scenario.textproto"

[ $# -gt 0 ] || set -- platoon --help
exec "$@"
