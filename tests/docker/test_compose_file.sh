#!/usr/bin/env bash
# Checks docker/ without a Docker engine (ctest "docker.compose"):
#  1. `docker-compose -f docker/docker-compose.yml config` accepts the file
#     (docker-compose is installed with apt when missing);
#  2. the committed compose file is `platoon compose 5` (generate-compose.sh 5);
#  3. every binary a service runs is built, every --option it passes is one
#     that binary's --help lists, every path it names is made by the image
#     (Dockerfile COPY from an existing source path, the volume, or the
#     entrypoint), every ${VAR} it interpolates has a default and is
#     documented, every environment variable it sets is read by the
#     entrypoint;
#  4. the DDS peers of the compose file are its services by name (no fixed
#     address anywhere), and render-dds-config.sh renders the template for
#     them;
#  5. the Dockerfile's build stage installs exactly scripts/debian-packages.txt
#     up to its "tests only" line
#     (one apt-get install, fed by that file only) and copies every folder
#     the packaged build adds; its runtime stage installs the project's .deb
#     and nothing else, whose Depends: are what docker/runtime-packages.sh
#     derives from the packaged binaries, all real, installed Debian packages.
# (ctest -L container builds the image and runs the compose file for real.)
set -uo pipefail
src="" bin=""
while [ $# -gt 0 ]; do
  case "$1" in
    --source-dir) src=$2; shift 2 ;;
    --bin-dir) bin=$2; shift 2 ;;
    *) echo "usage: $0 --source-dir DIR --bin-dir DIR" >&2; exit 2 ;;
  esac
done
[ -n "$src" ] && [ -n "$bin" ] || { echo "usage: $0 --source-dir DIR --bin-dir DIR" >&2; exit 2; }
fail() { echo "docker: FAIL: $*"; exit 1; }
say() { echo "docker: $*"; }
compose="$src/docker/docker-compose.yml"
dockerfile="$src/docker/Dockerfile"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# ---- 1. docker-compose config ----------------------------------------------
if ! command -v docker-compose >/dev/null; then
  say "installing docker-compose (apt)"
  sudo_cmd=""; [ "$(id -u)" -eq 0 ] || sudo_cmd="sudo"
  { $sudo_cmd apt-get update -qq &&
    DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq --no-install-recommends docker-compose; } ||
    fail "docker-compose is missing and apt-get install docker-compose failed"
fi
# Profiles on, so the optional services are checked too. No daemon is needed.
COMPOSE_PROFILES=can,tools docker-compose -f "$compose" config > "$work/config.yml" 2> "$work/config.err" ||
  fail "docker-compose config rejects $compose: $(cat "$work/config.err")"
[ -s "$work/config.yml" ] || fail "docker-compose config printed nothing"
say "docker-compose config: ok ($(docker-compose version --short 2>/dev/null))"

# ---- 2. generated --------------------------------------------------------------
"$bin/platoon" compose 5 > "$work/generated.yml" || fail "platoon compose 5 failed"
diff -u "$compose" "$work/generated.yml" > "$work/generated.diff" ||
  fail "docker/docker-compose.yml is not platoon compose 5 (regenerate it: docker/generate-compose.sh 5 > docker/docker-compose.yml):
$(head -40 "$work/generated.diff")"
say "docker-compose.yml equals platoon compose 5 (the option tables' command lines)"
"$bin/platoon" compose 1 > /dev/null 2>&1 && fail "platoon compose 1 was accepted (the plan needs 2..100 vehicles)"

# ---- 3. binaries, options, paths, variables --------------------------------
py=/usr/bin/python3
[ -x "$py" ] || py=$(command -v python3) || fail "no python3 (docker-compose depends on it)"
"$py" - "$work/config.yml" "$compose" "$src" "$bin" "$dockerfile" <<'PY' || exit 1
import os, re, subprocess, sys
import yaml

config_file, compose_file, src, bindir, dockerfile = sys.argv[1:]
config = yaml.safe_load(open(config_file))
raw = open(compose_file).read()
errors = []

def err(msg):
    errors.append(msg)

services = config.get("services", {})
expected = {"channel-emulator", "recorder", "can-gateway", "tools"} | {f"agent-{i}" for i in range(5)}
if set(services) != expected:
    err(f"services {sorted(services)} != {sorted(expected)}")

# Paths the image has: COPY destinations of the runtime stage, its volume,
# and what the entrypoint writes.
stages = re.split(r"(?m)^FROM ", open(dockerfile).read())
runtime = stages[-1]
image_paths = set()
for m in re.finditer(r"(?m)^COPY (?!--from)(\S+) (\S+)$", runtime):
    source, dest = m.group(1), m.group(2)
    if not os.path.exists(os.path.join(src, source)):
        err(f"Dockerfile COPY {source}: no such path in the source tree")
    image_paths.add(dest.rstrip("/"))
# What the .deb installs (cmake/Packaging.cmake) and the results directory
# the runtime stage makes for the compose file's volume.
image_paths.add("/usr/share/platoon-hil")
if re.search(r"mkdir -p /var/lib/platoon/results", runtime):
    image_paths.add("/var/lib/platoon/results")
if re.search(r"(?m)^VOLUME ", runtime):
    err("the Dockerfile declares a VOLUME: every container would get an anonymous volume")
entrypoint = open(os.path.join(src, "docker/entrypoint.sh")).read()
for made in ("/tmp/platoon/cyclonedds.xml", "/tmp/platoon/scenario.textproto"):
    if made.rsplit("/", 1)[1] not in entrypoint:
        err(f"the entrypoint does not make {made}")
    image_paths.add(made)

def in_image(path):
    return any(path == p or path.startswith(p + "/") for p in image_paths)

helps = {}
def help_of(words):
    key = tuple(words)
    if key not in helps:
        out = subprocess.run(words + ["--help"], capture_output=True, text=True, timeout=30)
        if out.returncode != 0:
            err(f"{' '.join(words)} --help exits {out.returncode}")
        helps[key] = out.stdout + out.stderr
    return helps[key]

for name, svc in services.items():
    cmd = svc.get("command")
    if not isinstance(cmd, list) or not cmd:
        err(f"{name}: command must be a list")
        continue
    exe = os.path.join(bindir, cmd[0])
    if not os.access(exe, os.X_OK):
        err(f"{name}: runs {cmd[0]}, not built in {bindir}")
        continue
    words = [exe]
    if cmd[0] == "platoon" and len(cmd) > 1 and not cmd[1].startswith("-"):
        words.append(cmd[1])
    text = help_of(words)
    for arg in cmd[1:]:
        if arg.startswith("--"):
            if not re.search(r"(^|[\s,])" + re.escape(arg) + r"\b", text):
                err(f"{name}: {cmd[0]} has no option {arg} (per {' '.join([cmd[0]] + words[1:])} --help)")
        elif arg.startswith("/"):
            if not in_image(arg):
                err(f"{name}: path {arg} is not made by the image")
    if "platoon" not in svc.get("networks", {}):
        err(f"{name}: not on the platoon network")
    env = svc.get("environment", {})
    for key in env:
        if not re.search(r"\$\{?" + key + r"\b", entrypoint):
            err(f"{name}: sets {key}, which the entrypoint does not read")
    for vol in svc.get("volumes", []):
        target = vol.get("target") if isinstance(vol, dict) else vol.split(":")[1]
        if not in_image(target):
            err(f"{name}: mounts at {target}, not a path of the image")

# Interpolated variables: each has a default, is documented in the header
# and in docker/README.md.
readme = open(os.path.join(src, "docker/README.md")).read()
header = "".join(l for l in raw.splitlines(True) if l.startswith("#"))
variables = sorted(set(re.findall(r"\$\{([A-Z0-9_]+)", raw)))
for var in variables:
    if not re.search(r"\$\{" + var + r":-", raw):
        err(f"${{{var}}} has no default")
    documented = var if not re.match(r"PLATOON_AGENT_\d+_PLANT", var) else "PLATOON_AGENT_<i>_PLANT"
    if documented not in header:
        err(f"{var} is not documented in the compose file's header")
    if documented not in readme:
        err(f"{var} is not documented in docker/README.md")
# Defaults that name files: they exist in the source tree (= the image).
for var, default in re.findall(r"\$\{(PLATOON_[A-Z_]+):-([^}]*)\}", raw):
    if default.endswith(".textproto") and not os.path.isfile(os.path.join(src, default)):
        err(f"${{{var}}} defaults to {default}: no such file")

# The build context and Dockerfile.
for name, svc in services.items():
    build = svc.get("build")
    if not build:
        err(f"{name}: no build")
        continue
    if os.path.realpath(os.path.join(build["context"], build["dockerfile"])) != os.path.realpath(dockerfile):
        err(f"{name}: build does not name docker/Dockerfile")

if errors:
    print("docker: FAIL:\n  " + "\n  ".join(errors))
    sys.exit(1)
print(f"docker: {len(services)} services: binaries, options, paths and {len(variables)} variables ok")
PY

# ---- 4. DDS: unicast to the services by name -----------------------------------
if grep -Eq 'ipv4_address|ipam|subnet' "$compose"; then fail "the compose file fixes addresses: $(grep -E 'ipv4_address|ipam|subnet' "$compose" | head -3)"; fi
services=$(COMPOSE_PROFILES= docker-compose -f "$compose" config --services 2>/dev/null | grep -v -x -e can-gateway -e tools | sort | tr '\n' ' ')
peers=$(sed -n 's/^ *PLATOON_DDS_PEERS: "\(.*\)"$/\1/p' "$compose")
[ "$(echo "$peers" | tr ' ' '\n' | sort | tr '\n' ' ')" = "$services" ] ||
  fail "PLATOON_DDS_PEERS ($peers) is not the platoon's services ($services)"
"$src/docker/render-dds-config.sh" --interface eth0 --peers "$peers" > "$work/cyclonedds.xml" || fail "render-dds-config.sh failed"
for p in $peers; do grep -q "<Peer address=\"$p\"/>" "$work/cyclonedds.xml" || fail "rendered config lacks peer $p"; done
grep -q '<NetworkInterface name="eth0"/>' "$work/cyclonedds.xml" || fail "rendered config lacks the interface"
grep -q '<AllowMulticast>false</AllowMulticast>' "$work/cyclonedds.xml" || fail "rendered config allows multicast"
if grep -q '@[A-Z_]*@' "$work/cyclonedds.xml"; then fail "unrendered placeholder: $(grep '@[A-Z_]*@' "$work/cyclonedds.xml")"; fi
if command -v xmllint >/dev/null; then xmllint --noout "$work/cyclonedds.xml" || fail "rendered config is not well-formed XML"; fi
# The netns plan (tests/netns) is still one address per process.
[ "$("$src/docker/generate-compose.sh" --addresses 5 | wc -l)" = 7 ] || fail "generate-compose.sh --addresses 5 is not 7 processes"
say "DDS: peers $peers (by name), rendered configuration ok"

# ---- 5. packages ---------------------------------------------------------------
build_stage=$(awk '/^FROM /{n++} n==1' "$dockerfile")
runtime_stage=$(awk '/^FROM /{n++} n==2' "$dockerfile")
# The checks below read a stage from a here-string, not from `echo | grep -q`:
# under pipefail, grep -q (or head) that exits at its first line leaves a
# still-writing echo to die of SIGPIPE, and the pipeline fails though the
# line matched (seen once in a loaded CI run).
grep -q '^FROM debian:bookworm AS build' <<< "${build_stage%%$'\n'*}" || fail "the first stage is not 'FROM debian:bookworm AS build'"
grep -q '^FROM debian:bookworm-slim' <<< "${runtime_stage%%$'\n'*}" || fail "the runtime stage is not debian:bookworm-slim"
# RUN instructions joined over their continuation lines.
join_runs() { sed -e ':a' -e '/\\$/N; s/\\\n//; ta' | grep '^RUN '; }
installs=$(echo "$build_stage" | join_runs | grep -c 'apt-get install')
[ "$installs" = 1 ] || fail "the build stage has $installs apt-get install instructions, want exactly 1"
install_run=$(echo "$build_stage" | join_runs | grep 'apt-get install')
grep -q '^COPY scripts/debian-packages.txt /tmp/debian-packages.txt$' <<< "$build_stage" ||
  fail "the build stage does not COPY scripts/debian-packages.txt"
grep -q '/tmp/debian-packages.txt' <<< "$install_run" || fail "the build stage's apt-get install is not fed by /tmp/debian-packages.txt"
# No package named on the install line itself: after 'install', only options.
extra=$(echo "$install_run" | sed -e 's/.*apt-get install//' -e 's/&&.*//' | tr ' ' '\n' | grep -v -e '^-' -e '^$' || true)
[ -z "$extra" ] || fail "the build stage installs packages that are not in scripts/debian-packages.txt: $extra"
# The filter the Dockerfile applies to the file gives the file's packages.
filter=$(echo "$install_run" | grep -o "sed -e '/^# ---- tests only/,\$d' -e 's/#\.\*//' -e '/^\[\[:space:\]\]\*\$/d'") || fail "the build stage's filter of the package list changed; update this test"
eval "$filter \"$src/scripts/debian-packages.txt\"" | sort > "$work/dockerfile-build-packages"
grep -q '^# ---- tests only' "$src/scripts/debian-packages.txt" || fail "scripts/debian-packages.txt has no '# ---- tests only' line"
sed -n '/^# ---- tests only/q;p' "$src/scripts/debian-packages.txt" | grep -v -E '^[[:space:]]*(#|$)' | sort > "$work/list-packages"
diff "$work/list-packages" "$work/dockerfile-build-packages" || fail "the Dockerfile's build-stage packages differ from scripts/debian-packages.txt up to its tests-only line"
say "build stage: exactly scripts/debian-packages.txt up to its tests-only line ($(wc -l < "$work/list-packages") packages)"

# Every folder the packaged build adds is copied into the build stage.
for d in $(sed -n 's/^add_subdirectory(\([a-z-]*\))$/\1/p' "$src/CMakeLists.txt" | grep -v -x -e tests -e bench); do
  grep -q "^COPY $d/ /src/$d/\$" <<< "$build_stage" || fail "the build stage does not copy $d/ (added by CMakeLists.txt)"
done
runtime_installs=$(join_runs <<< "$runtime_stage" | grep 'apt-get install')
grep -q -- '--no-install-recommends /tmp/deb/platoon-hil_\*\.deb' <<< "$runtime_installs" ||
  fail "the runtime stage does not install the .deb"
[ "$(echo "$runtime_stage" | join_runs | grep -c 'apt-get install')" = 1 ] || fail "the runtime stage installs more than the .deb"
grep -q 'cpack -G DEB' <<< "$(join_runs <<< "$build_stage")" || fail "the build stage does not make the .deb with cpack"
packaged=$(sed -n '/^set(PLATOON_PACKAGED_EXECUTABLES/,/)/p' "$src/cmake/Packaging.cmake" | sed -e 's/set(PLATOON_PACKAGED_EXECUTABLES//' -e 's/)//' | tr -s ' \n' ' ')
[ -n "$packaged" ] || fail "no PLATOON_PACKAGED_EXECUTABLES in cmake/Packaging.cmake"
binaries=()
for b in $packaged; do
  [ -x "$bin/$b" ] || fail "the package ships $b, not built in $bin"
  grep -q "install(TARGETS.*\b$b\b" "$src"/*/CMakeLists.txt || fail "$b has no install() rule"
  binaries+=("$bin/$b")
done
"$src/docker/runtime-packages.sh" "${binaries[@]}" > "$work/runtime-packages" || fail "runtime-packages.sh failed"
for p in $(cat "$work/runtime-packages"); do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || fail "runtime package $p is not an installed Debian package"
done
grep -q "$(tr '\n' ' ' < "$work/runtime-packages" | sed 's/ $//')" "$dockerfile" ||
  fail "the Dockerfile's comment on the runtime packages is stale; it is now: $(tr '\n' ' ' < "$work/runtime-packages")"
grep -q "$(tr '\n' ' ' < "$work/runtime-packages" | sed 's/ $//')" "$src/docker/README.md" ||
  fail "docker/README.md's runtime package list is stale; it is now: $(tr '\n' ' ' < "$work/runtime-packages")"
"$src/docker/runtime-packages.sh" --depends "${binaries[@]}" > "$work/depends" || fail "runtime-packages.sh --depends failed"
for p in $(cat "$work/runtime-packages"); do grep -q "\b$p (>= " "$work/depends" || fail "Depends: lacks $p: $(cat "$work/depends")"; done
say "runtime stage: the .deb; Depends: $(cat "$work/depends") (docker/runtime-packages.sh of ${#binaries[@]} binaries)"
say "PASS"
