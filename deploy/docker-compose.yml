# nadc on docker compose: one container per service on one bridge network, realtime mode.
# The images build from source (deploy/docker/Dockerfile, the repository root as context):
#
#   docker compose -f deploy/docker-compose.yml up --build -d     # or docker-compose (v1)
#   curl -s http://127.0.0.1:9464/healthz             # the monitor, published on the host
#   docker-compose -f deploy/docker-compose.yml down
# See deploy/README.md. Variables (all optional):
#   NADC_TAG             image tag                                (default latest)
#   NADC_CCACHE          image whose /var/cache/nadc/ccache seeds the builder's compiler cache
#                        (default: none; deploy/README.md, "Fast rebuilds")
#   NADC_JOBS            parallel compile jobs of the build       (default: every CPU)
#   NADC_SCENARIO        scenario file mounted into every service (default ./docker/scenario.yaml)
#   NADC_DOMAIN          DDS domain id                            (default 0)
#   NADC_HTTP_PUBLISH    host address:port of the monitor's HTTP  (default 127.0.0.1:9464)
#   NADC_RECORD_NAME     folder of the recorder in the records volume (default latest)
#   NADC_PROMETHEUS_PUBLISH  host address:port of Prometheus (profile observability;
#                        default 127.0.0.1:9090)
#   NADC_PROMETHEUS_BASE base image of the Prometheus image (default debian:bookworm-slim)

x-build: &build  # every image: a target of deploy/docker/Dockerfile
  context: ..
  dockerfile: deploy/docker/Dockerfile
  args:
    NADC_CCACHE: ${NADC_CCACHE:-ccache-empty}
    NADC_JOBS: ${NADC_JOBS:-}

x-service: &service
  init: true                # tini as PID 1: signals reach the service, `down` is quick
  restart: unless-stopped
  networks: [nadc]
  volumes:
    - ${NADC_SCENARIO:-./docker/scenario.yaml}:/etc/nadc/scenario.yaml:ro
    - ./profiles/compose.xml:/etc/nadc/profiles/compose.xml:ro

services:
  plant:
    <<: *service
    image: nadc/plant:${NADC_TAG:-latest}
    build: {<<: *build, target: plant}
    # Step 0 waits until RobotState has its 3 readers (controller, planner, monitor): the
    # realtime clock starts once the controller has answered state 0.
    command: [--scenario, /etc/nadc/scenario.yaml, --profile, /etc/nadc/profiles/compose.xml,
              --mode, realtime, --domain, "${NADC_DOMAIN:-0}", --robot-id, "1",
              --wait-readers, "3"]

  controller:
    <<: *service
    image: nadc/controller:${NADC_TAG:-latest}
    build: {<<: *build, target: controller}
    # The estimator state survives a restart or re-creation of the container: volume
    # `checkpoints` on the home of user nadc (owned by it: docker fills an empty volume from
    # the image), the files in its checkpoints/ folder.
    command: [--scenario, /etc/nadc/scenario.yaml, --profile, /etc/nadc/profiles/compose.xml,
              --mode, realtime, --domain, "${NADC_DOMAIN:-0}",
              --checkpoint-dir, /var/lib/nadc/checkpoints]
    volumes:
      - ${NADC_SCENARIO:-./docker/scenario.yaml}:/etc/nadc/scenario.yaml:ro
      - ./profiles/compose.xml:/etc/nadc/profiles/compose.xml:ro
      - checkpoints:/var/lib/nadc

  planner:
    <<: *service
    image: nadc/planner:${NADC_TAG:-latest}
    build: {<<: *build, target: planner}
    # Reference readers: controller, monitor.
    command: [--scenario, /etc/nadc/scenario.yaml, --profile, /etc/nadc/profiles/compose.xml,
              --mode, realtime, --domain, "${NADC_DOMAIN:-0}", --robot-id, "1",
              --wait-readers, "2"]

  monitor:
    <<: *service
    image: nadc/monitor:${NADC_TAG:-latest}
    build: {<<: *build, target: monitor}
    # In a container the HTTP server must listen on every interface of the container.
    command: [--scenario, /etc/nadc/scenario.yaml, --profile, /etc/nadc/profiles/compose.xml,
              --mode, realtime, --domain, "${NADC_DOMAIN:-0}", --http, "0.0.0.0:9464"]
    ports:
      - "${NADC_HTTP_PUBLISH:-127.0.0.1:9464}:9464"

  # `docker-compose --profile recorder up -d recorder`: every topic to CSV in the volume
  # `records` (folder $NADC_RECORD_NAME), until it is stopped.
  recorder:
    <<: *service
    profiles: [recorder]
    image: nadc/cli:${NADC_TAG:-latest}
    build: {<<: *build, target: cli}
    restart: "no"
    command: [record, --out, "/var/lib/nadc/records/${NADC_RECORD_NAME:-latest}",
              --profile, /etc/nadc/profiles/compose.xml, --domain, "${NADC_DOMAIN:-0}"]
    volumes:
      - ${NADC_SCENARIO:-./docker/scenario.yaml}:/etc/nadc/scenario.yaml:ro
      - ./profiles/compose.xml:/etc/nadc/profiles/compose.xml:ro
      - records:/var/lib/nadc/records

  # `docker-compose run --rm cli COMMAND …`: the nadc command on the compose network, e.g.
  #   docker-compose run --rm cli echo HealthStatus --count 5 --json \
  #     --profile /etc/nadc/profiles/compose.xml
  cli:
    <<: *service
    profiles: [tools]
    image: nadc/cli:${NADC_TAG:-latest}
    build: {<<: *build, target: cli}
    restart: "no"

  # `docker-compose --profile observability up -d`: Prometheus (Debian's package) scraping the
  # monitor every 2 s, with the rules of deploy/prometheus/rules (inconsistent estimator,
  # deadline misses, DEGRADED, FAULT, monitor down); alerts at /api/v1/alerts.
  prometheus:
    profiles: [observability]
    image: nadc/prometheus:${NADC_TAG:-latest}
    build:
      context: ..
      dockerfile: deploy/prometheus/Dockerfile
      args:
        PROMETHEUS_BASE: ${NADC_PROMETHEUS_BASE:-debian:bookworm-slim}
    init: true
    restart: unless-stopped
    networks: [nadc]
    depends_on: [monitor]
    ports:
      - "${NADC_PROMETHEUS_PUBLISH:-127.0.0.1:9090}:9090"
    volumes:
      - prometheus:/var/lib/prometheus

networks:
  nadc:
    driver: bridge

volumes:
  records:
  checkpoints:
  prometheus:
