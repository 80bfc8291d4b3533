# nadc service images, built from source on any Docker host: a Debian 12 builder compiles the
# five executables; small Debian 12 runtimes (no compiler, user nadc, uid 10001) hold one each.
# The build context is the repository root (/.dockerignore keeps build folders, results and
# .git out):
#   docker compose -f deploy/docker-compose.yml up --build         (or docker-compose, v1)
#   docker build -f deploy/docker/Dockerfile --target monitor -t nadc/monitor .
#
# Stages:
#   build-deps   debian:bookworm and the [build] packages of scripts/packages.txt (installed with
#                apt only when the base lacks them: on a base prepared with them, as the compose
#                test does offline, nothing is installed and no network is needed)
#   builder      Release build of nadc-plant, nadc-controller, nadc-planner, nadc-monitor and nadc
#                (no tests, no benchmarks) in /build; stripped into /out/bin, their runtime
#                libraries checked against runtime-packages.txt (stage-executables.sh)
#   runtime      debian:bookworm-slim, the runtime packages, user nadc, the Fast DDS profiles
#   plant, controller, planner, cli, monitor   one executable each (monitor last: the default)
#
# Compiler cache: the builder compiles through ccache, whose cache (/var/cache/nadc/ccache)
# starts from the image named by the build argument NADC_CCACHE: by default an empty one, so a
# build is complete on its own. Give it the builder of an earlier build and only what changed
# since compiles (deploy/README.md, "Fast rebuilds"):
#   docker build -f deploy/docker/Dockerfile --target builder -t nadc/builder .   # after a build
#   NADC_CCACHE=nadc/builder docker compose -f deploy/docker-compose.yml build   # the next ones
# (No RUN --mount cache: the classic builder, which docker-compose v1 uses on Debian 12 by
# default, rejects it, and a Dockerfile cannot offer it to BuildKit alone.)
# NADC_JOBS: parallel compile jobs (default: every CPU of the build).
ARG NADC_CCACHE=ccache-empty

FROM debian:bookworm AS build-deps
COPY scripts/packages.sh scripts/packages.txt /usr/local/share/nadc/
RUN /usr/local/share/nadc/packages.sh --install /usr/local/share/nadc/packages.txt build \
 && rm -rf /var/lib/apt/lists/*

FROM build-deps AS ccache-empty
RUN mkdir -p /var/cache/nadc/ccache

FROM ${NADC_CCACHE} AS ccache

FROM build-deps AS builder
COPY --from=ccache /var/cache/nadc/ccache /var/cache/nadc/ccache
ENV CCACHE_DIR=/var/cache/nadc/ccache CCACHE_MAXSIZE=2G
# Only what the five executables are built from: a change elsewhere (docs, tests, deploy files)
# leaves this stage cached.
WORKDIR /src
COPY CMakeLists.txt ./
COPY core core
COPY idl idl
COPY services services
COPY plant_sim plant_sim
COPY clients clients
# nadc's default scenario, built into every executable (services/common/CMakeLists.txt)
COPY deploy/scenarios/nadc.yaml deploy/scenarios/
COPY deploy/docker/stage-executables.sh deploy/docker/runtime-packages.txt deploy/docker/
ARG NADC_JOBS
RUN set -eu; \
    ccache --zero-stats >/dev/null; \
    cmake -S /src -B /build -G Ninja -DCMAKE_BUILD_TYPE=Release \
      -DNADC_WITH_TESTS=OFF -DNADC_WITH_BENCH=OFF \
      -DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache >/dev/null; \
    cmake --build /build -j"${NADC_JOBS:-$(nproc)}" \
      --target nadc-plant nadc-controller nadc-planner nadc-monitor nadc; \
    deploy/docker/stage-executables.sh /build/bin /out; \
    ccache --show-stats | grep -E 'Hits|Misses|Cache size' || true; \
    rm -rf /build

FROM debian:bookworm-slim AS runtime
# Install the runtime libraries that the base image lacks.
COPY scripts/packages.sh deploy/docker/runtime-packages.txt /usr/local/share/nadc/
RUN /usr/local/share/nadc/packages.sh --install /usr/local/share/nadc/runtime-packages.txt \
 && rm -rf /var/lib/apt/lists/*

# An unprivileged user; /var/lib/nadc/records is where `nadc record` writes (a volume).
RUN useradd --system --uid 10001 --user-group --home-dir /var/lib/nadc --shell /usr/sbin/nologin nadc \
 && mkdir -p /var/lib/nadc/records /etc/nadc/profiles \
 && chown -R nadc:nadc /var/lib/nadc

# The profiles are also mounted from deploy/profiles by docker-compose.yml; these copies make
# the images usable on their own (docker run … --profile /etc/nadc/profiles/compose.xml).
COPY deploy/profiles/*.xml /etc/nadc/profiles/
USER nadc:nadc
WORKDIR /var/lib/nadc

FROM runtime AS plant
COPY --from=builder /out/bin/nadc-plant /usr/local/bin/nadc-plant
ENTRYPOINT ["/usr/local/bin/nadc-plant"]
CMD ["--help"]

FROM runtime AS controller
COPY --from=builder /out/bin/nadc-controller /usr/local/bin/nadc-controller
ENTRYPOINT ["/usr/local/bin/nadc-controller"]
CMD ["--help"]

FROM runtime AS planner
COPY --from=builder /out/bin/nadc-planner /usr/local/bin/nadc-planner
ENTRYPOINT ["/usr/local/bin/nadc-planner"]
CMD ["--help"]

FROM runtime AS cli
COPY --from=builder /out/bin/nadc /usr/local/bin/nadc
ENTRYPOINT ["/usr/local/bin/nadc"]
CMD ["--help"]

# Last, so that a build without --target gives the monitor.
FROM runtime AS monitor
COPY --from=builder /out/bin/nadc-monitor /usr/local/bin/nadc-monitor
EXPOSE 9464
# /healthz answers 200 when every robot is OK and 503 otherwise.
HEALTHCHECK --interval=5s --timeout=3s --start-period=30s --retries=3 \
  CMD curl -fsS -o /dev/null http://127.0.0.1:9464/healthz || exit 1
ENTRYPOINT ["/usr/local/bin/nadc-monitor"]
CMD ["--help"]
