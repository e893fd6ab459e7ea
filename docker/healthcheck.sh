#!/bin/sh
# platoon-healthcheck (the image's HEALTHCHECK): healthy when every binary
# loads and answers --version (all its shared libraries are there), the
# entrypoint rendered the DDS configuration it was asked for, and the run's
# scenario (with PLATOON_PROFILE folded in) loads and validates.
set -eu
for b in platoon channel-emulator vehicle-agent can-gateway ecu-emulator; do
  "$b" --version > /dev/null 2>&1 || { echo "unhealthy: $b --version fails"; exit 1; }
done
if [ -n "${PLATOON_DDS_PEERS:-}" ]; then
  grep -q '<CycloneDDS>' /tmp/platoon/cyclonedds.xml 2>/dev/null ||
    { echo "unhealthy: no /tmp/platoon/cyclonedds.xml"; exit 1; }
fi
if [ -f /tmp/platoon/scenario.textproto ]; then
  platoon validate /tmp/platoon/scenario.textproto > /dev/null 2>&1 ||
    { echo "unhealthy: /tmp/platoon/scenario.textproto does not validate"; exit 1; }
fi
analyzer --help > /dev/null 2>&1 || { echo "unhealthy: analyzer --help fails"; exit 1; }
echo healthy
