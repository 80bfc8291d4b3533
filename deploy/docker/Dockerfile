# nadc service images: a small Debian 12 runtime (no compiler) with one nadc executable each.
#
# The build context is prepared by deploy/docker/stage-context.sh from a host build:
#   bin/                     nadc-plant, nadc-controller, nadc-planner, nadc-monitor, nadc
#   profiles/                the Fast DDS profiles of deploy/profiles
#   runtime-packages.txt     the runtime libraries those binaries link
# The binaries must come from a Debian 12 build (they link bookworm's libraries).
#
# Targets: plant, controller, planner, monitor, cli (the `nadc` command). With compose:
#   docker-compose -f deploy/docker-compose.yml build
FROM debian:bookworm-slim AS runtime

# Install the runtime libraries that the base image lacks (on a base prepared with them,
# as the compose test does offline, nothing is installed and no network is needed).
COPY runtime-packages.txt /usr/local/share/nadc/runtime-packages.txt
RUN set -eu; \
    missing=""; \
    for p in $(grep -v '^[[:space:]]*#' /usr/local/share/nadc/runtime-packages.txt); do \
      dpkg-query -W -f='${Status}\n' "$p" 2>/dev/null | grep -q 'install ok installed' \
        || missing="$missing $p"; \
    done; \
    if [ -n "$missing" ]; then \
      echo "installing:$missing"; \
      apt-get update; \
      DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends $missing; \
      rm -rf /var/lib/apt/lists/*; \
    fi

# An unprivileged user; /var/lib/nadc/records is where `nadc record` writes (a volume).
RUN useradd --system --uid 10001 --user-group --home-dir /var/lib/nadc --shell /usr/sbin/nologin nadc \
 && mkdir -p /var/lib/nadc/records /etc/nadc/profiles \
 && chown -R nadc:nadc /var/lib/nadc

# The profiles are also mounted from deploy/profiles by docker-compose.yml; these copies make
# the images usable on their own (docker run … --profile /etc/nadc/profiles/compose.xml).
COPY profiles/ /etc/nadc/profiles/
USER nadc:nadc
WORKDIR /var/lib/nadc

FROM runtime AS plant
COPY bin/nadc-plant /usr/local/bin/nadc-plant
ENTRYPOINT ["/usr/local/bin/nadc-plant"]
CMD ["--help"]

FROM runtime AS controller
COPY bin/nadc-controller /usr/local/bin/nadc-controller
ENTRYPOINT ["/usr/local/bin/nadc-controller"]
CMD ["--help"]

FROM runtime AS planner
COPY bin/nadc-planner /usr/local/bin/nadc-planner
ENTRYPOINT ["/usr/local/bin/nadc-planner"]
CMD ["--help"]

FROM runtime AS cli
COPY bin/nadc /usr/local/bin/nadc
ENTRYPOINT ["/usr/local/bin/nadc"]
CMD ["--help"]

# Last, so that a build without --target gives the monitor.
FROM runtime AS monitor
COPY bin/nadc-monitor /usr/local/bin/nadc-monitor
EXPOSE 9464
# /healthz answers 200 when every robot is OK and 503 otherwise.
HEALTHCHECK --interval=5s --timeout=3s --start-period=30s --retries=3 \
  CMD curl -fsS -o /dev/null http://127.0.0.1:9464/healthz || exit 1
ENTRYPOINT ["/usr/local/bin/nadc-monitor"]
CMD ["--help"]
