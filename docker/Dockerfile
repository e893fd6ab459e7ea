# syntax=docker/dockerfile:1
# The platoon HIL emulator as one image: build stage with the -dev packages,
# slim runtime stage with the binaries, scenarios/, profiles/ and only the
# shared libraries they link. Build from the repository root:
#   docker build -f docker/Dockerfile -t platoon-hil .
# (docker compose -f docker/docker-compose.yml build does the same).

# ---- build ------------------------------------------------------------------
FROM debian:bookworm AS build
# The build stage installs exactly scripts/debian-packages.txt, the project's
# one package list (tests/docker checks it); comments and blank lines dropped.
COPY scripts/debian-packages.txt /tmp/debian-packages.txt
RUN apt-get update \
 && sed -e 's/#.*//' -e '/^[[:space:]]*$/d' /tmp/debian-packages.txt \
    | xargs apt-get install -y --no-install-recommends \
 && rm -rf /var/lib/apt/lists/*
WORKDIR /src
COPY . /src
# The release preset; tests and benchmarks are built and run by scripts/test.sh.
RUN cmake --preset release -DPLATOON_BUILD_TESTS=OFF -DPLATOON_BUILD_BENCH=OFF \
 && cmake --build --preset release --target platoon channel-emulator vehicle-agent \
          can-gateway ecu-emulator analyzer \
 && mkdir -p /out/bin \
 && cp build/release/bin/platoon build/release/bin/channel-emulator \
       build/release/bin/vehicle-agent build/release/bin/can-gateway \
       build/release/bin/ecu-emulator build/release/bin/analyzer /out/bin/ \
 && strip --strip-debug /out/bin/* \
 && docker/runtime-packages.sh /out/bin/* > /out/runtime-packages.txt \
 && cat /out/runtime-packages.txt

# ---- runtime ----------------------------------------------------------------
FROM debian:bookworm-slim AS runtime
# Exactly the packages holding the libraries the binaries link (DT_NEEDED,
# resolved by ldd, owner from dpkg -S: docker/runtime-packages.sh), today
# libc6 libddsc0debian libfmt9 libgcc-s1 libprotobuf32 libspdlog1.10 libssl3 libstdc++6.
COPY --from=build /out/runtime-packages.txt /tmp/runtime-packages.txt
RUN apt-get update \
 && xargs apt-get install -y --no-install-recommends < /tmp/runtime-packages.txt \
 && rm -rf /var/lib/apt/lists/* /tmp/runtime-packages.txt
COPY --from=build /out/bin/ /opt/platoon/bin/
COPY scenarios/ /opt/platoon/scenarios/
COPY profiles/ /opt/platoon/profiles/
COPY can-gateway/dbc/ /opt/platoon/dbc/
COPY docker/cyclonedds.xml.in /opt/platoon/share/cyclonedds.xml.in
COPY docker/render-dds-config.sh /usr/local/bin/render-dds-config.sh
COPY docker/entrypoint.sh /usr/local/bin/platoon-entrypoint
COPY docker/healthcheck.sh /usr/local/bin/platoon-healthcheck
RUN useradd --system --uid 10001 --user-group --home-dir /var/lib/platoon --create-home platoon \
 && mkdir -p /var/lib/platoon/results \
 && chown platoon:platoon /var/lib/platoon/results \
 && /opt/platoon/bin/platoon validate /opt/platoon/scenarios/*.textproto
ENV PATH=/opt/platoon/bin:$PATH
WORKDIR /opt/platoon
USER platoon
# Results of `platoon record` (the compose file mounts the volume platoon-results here).
VOLUME ["/var/lib/platoon/results"]
HEALTHCHECK --interval=30s --timeout=10s --start-period=5s --retries=3 CMD ["platoon-healthcheck"]
ENTRYPOINT ["platoon-entrypoint"]
CMD ["platoon", "--help"]
