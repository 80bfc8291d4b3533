# The fleet: a multi-robot plant, a primary and a hot-standby controller, the planner, the
# monitor and a Fast DDS Discovery Server, as an override of docker-compose.yml:
#
#   docker-compose -f deploy/docker-compose.yml -f deploy/docker-compose.fleet.yml up --build -d
#   curl -s http://127.0.0.1:9464/healthz     # per robot: owner {writer, controller, strength}
#   docker-compose -f deploy/docker-compose.yml -f deploy/docker-compose.fleet.yml stop controller
#                                              # the standby (strength 50) owns every robot
#
# One plant process simulates the robots $NADC_FLEET_ROBOTS (default 1-10); the planner plans
# them; the primary (ownership strength 100) and the standby (`--standby`, 50) both control
# every robot they see, and DDS EXCLUSIVE ownership of WheelTorque (realtime) lets only the
# strongest live one drive a robot: it passes to the standby when the primary's writer goes
# (a clean stop) or its commands miss the readers' 200 ms deadline (a kill, a stall). Both
# share the volume `checkpoints`: while the standby owns the robots it keeps writing their
# checkpoints, so a restarted primary resumes warm and takes the robots back (stronger).
#
# Discovery: every participant is a CLIENT of the discovery service (no multicast discovery),
# with deploy/profiles/compose-ds-client.xml mounted where docker-compose.yml mounts
# compose.xml, so the services' commands stay as they are. Fast DDS 2.9.1 expands no variable
# in XML and a client's server list needs the server's address: the network has the fixed
# subnet 10.213.77.0/24 and the server the fixed address 10.213.77.2 (the other containers get
# addresses of 10.213.77.128/25 only, so none can take it). To use another subnet, change it
# here and FLEET_SUBNET / FLEET_SERVER_ADDRESS in deploy/docker/compose-profile.py together,
# then run that script (its --check fails while they disagree). deploy/README.md, "Fleet".
# Variables (all optional, besides those of docker-compose.yml):
#   NADC_FLEET_ROBOTS      robot ids of the plant and the planner  (default 1-10)
#   NADC_DISCOVERY_BASE    base image of the discovery image       (default debian:bookworm-slim)

x-client-profile: &client_profile ./profiles/compose-ds-client.xml:/etc/nadc/profiles/compose.xml:ro

services:
  discovery:
    image: nadc/discovery:${NADC_TAG:-latest}
    build:
      context: ..
      dockerfile: deploy/discovery/Dockerfile
      args:
        DISCOVERY_BASE: ${NADC_DISCOVERY_BASE:-debian:bookworm-slim}
    init: true
    restart: unless-stopped
    networks:
      nadc:
        ipv4_address: 10.213.77.2
    volumes:
      - ./profiles/compose-ds-server.xml:/etc/nadc/profiles/compose-ds-server.xml:ro

  plant:
    # Step 0 waits until each robot's RobotState has its 4 readers (controller, standby,
    # planner, monitor).
    command: [--scenario, /etc/nadc/scenario.yaml, --profile, /etc/nadc/profiles/compose.xml,
              --mode, realtime, --domain, "${NADC_DOMAIN:-0}",
              --robots, "${NADC_FLEET_ROBOTS:-1-10}", --wait-readers, "4"]
    depends_on: [discovery]
    volumes: [*client_profile]

  controller:
    depends_on: [discovery]
    volumes: [*client_profile]

  # The hot standby: the controller's image and volumes (the shared checkpoints), strength 50.
  standby:
    extends: {file: docker-compose.yml, service: controller}
    command: [--scenario, /etc/nadc/scenario.yaml, --profile, /etc/nadc/profiles/compose.xml,
              --mode, realtime, --domain, "${NADC_DOMAIN:-0}",
              --checkpoint-dir, /var/lib/nadc/checkpoints, --standby]
    depends_on: [discovery]
    volumes: [*client_profile]

  planner:
    # Reference readers: controller, standby, monitor.
    command: [--scenario, /etc/nadc/scenario.yaml, --profile, /etc/nadc/profiles/compose.xml,
              --mode, realtime, --domain, "${NADC_DOMAIN:-0}",
              --robots, "${NADC_FLEET_ROBOTS:-1-10}", --wait-readers, "3"]
    depends_on: [discovery]
    volumes: [*client_profile]

  monitor:
    depends_on: [discovery]
    volumes: [*client_profile]

  recorder:
    depends_on: [discovery]
    volumes: [*client_profile]

  cli:
    depends_on: [discovery]
    volumes: [*client_profile]

networks:
  nadc:
    ipam:
      config:
        - subnet: 10.213.77.0/24
          ip_range: 10.213.77.128/25
          gateway: 10.213.77.1
