# cohelm as containers, one service per container (README, section Containers). Works with
# Debian 12's docker-compose 1.29 and with the Compose v2 plugin: no top-level `name:`; the
# project name comes from docker/.env (COMPOSE_PROJECT_NAME) or -p.
#
# Roles (profiles): `robot` = vehicle_io (the companion computer); `surface` = vision,
# control, haptic_console, recorder (the topside machine); `trial` = the trial runner, a
# one-shot (`run --rm trial live ...`). One machine with both profiles is the simulation demo
# (`./cohelm demo --containers`). Per machine, an env file chooses the Cyclone config and the
# tether's addresses (docker/robot.env, docker/surface.env), e.g. on the robot:
#   docker-compose -f docker/docker-compose.yml --env-file docker/robot.env up -d
#
# Environment (all optional; defaults are the one-machine simulation):
#   COHELM_IMAGE              image (default localhost/cohelm:latest; tools/containers.sh tags it)
#   COHELM_DDS_CONFIG         file in deploy/cyclonedds: loopback.xml, robot.xml or surface.xml
#   SURFACE_IP, VEHICLE_IP    the tether's addresses read by robot.xml / surface.xml
#   COHELM_TETHER_IF          the tether's interface (default eth0)
#   COHELM_DOMAIN             DDS domain id (default 0)
#   COHELM_RUNS_DIR           host folder for recordings and trial output, mounted at the same
#                             path (default ../runs, mounted at /opt/cohelm/runs)
#   COHELM_<SERVICE>_ARGS     extra arguments of one service, split like a shell line
#                             (e.g. COHELM_HAPTIC_CONSOLE_ARGS="--device sdl")
# host networking: DDS discovery needs the machine's interfaces (loopback here; the tether in
# a field run), and no container network or NAT sits between the services and the tether.

x-cohelm: &cohelm
  image: ${COHELM_IMAGE:-localhost/cohelm:latest}
  build:
    context: ..
    dockerfile: docker/Dockerfile
  network_mode: host
  environment:
    CYCLONEDDS_URI: file:///opt/cohelm/deploy/cyclonedds/${COHELM_DDS_CONFIG:-loopback.xml}
    COHELM_DOMAIN: "${COHELM_DOMAIN:-0}"
    SURFACE_IP: "${SURFACE_IP:-192.168.2.1}"
    VEHICLE_IP: "${VEHICLE_IP:-192.168.2.2}"
    COHELM_TETHER_IF: "${COHELM_TETHER_IF:-eth0}"
  volumes:
    - ${COHELM_RUNS_DIR:-../runs}:${COHELM_RUNS_DIR:-/opt/cohelm/runs}
  # SIGTERM is the clean stop (exit 0, not restarted); a crash (non-zero exit, a signal) is
  # restarted, as systemd's Restart=on-failure does; vehicle_io's failsafe holds the
  # thrusters at zero meanwhile.
  stop_signal: SIGTERM
  stop_grace_period: 5s
  restart: on-failure

services:
  vehicle_io:
    <<: *cohelm
    profiles: [robot]
    command: /opt/cohelm/build/bin/vehicle_io --config /opt/cohelm/deploy/config/vehicle_io.yaml ${COHELM_VEHICLE_IO_ARGS:-}
  vision:
    <<: *cohelm
    profiles: [surface]
    command: /opt/cohelm/build/bin/vision --config /opt/cohelm/deploy/config/vision.yaml ${COHELM_VISION_ARGS:-}
  control:
    <<: *cohelm
    profiles: [surface]
    command: /opt/cohelm/build/bin/control --config /opt/cohelm/deploy/config/control.yaml ${COHELM_CONTROL_ARGS:-}
  haptic_console:
    <<: *cohelm
    profiles: [surface]
    command: /opt/cohelm/build/bin/haptic_console --config /opt/cohelm/deploy/config/haptic_console.yaml ${COHELM_HAPTIC_CONSOLE_ARGS:-}
  recorder:
    <<: *cohelm
    profiles: [surface]
    command: /opt/cohelm/build/bin/recorder --config /opt/cohelm/deploy/config/recorder.yaml ${COHELM_RECORDER_ARGS:-}
  trial:
    <<: *cohelm
    profiles: [trial]
    restart: "no"
    entrypoint: ["/opt/cohelm/build/bin/trial", "--config", "/opt/cohelm/deploy/config/trial.yaml"]
    command: ["live"]
