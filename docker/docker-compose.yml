# The robot and surface roles as containers. host networking: DDS discovery needs the
# machine's interfaces (loopback here; the tether in a field run, with the robot/surface
# Cyclone configs).
name: cohelm
x-cohelm: &cohelm
  build:
    context: ..
    dockerfile: docker/Dockerfile
  image: cohelm:latest
  network_mode: host
  environment:
    CYCLONEDDS_URI: file:///opt/cohelm/deploy/cyclonedds/loopback.xml
    COHELM_DOMAIN: "0"
  stop_signal: SIGTERM
  stop_grace_period: 5s
  restart: on-failure
services:
  vehicle_io:
    <<: *cohelm
    command: ["/opt/cohelm/build/bin/vehicle_io", "--config", "/opt/cohelm/deploy/config/vehicle_io.yaml"]
  vision:
    <<: *cohelm
    command: ["/opt/cohelm/build/bin/vision", "--config", "/opt/cohelm/deploy/config/vision.yaml"]
  control:
    <<: *cohelm
    command: ["/opt/cohelm/build/bin/control", "--config", "/opt/cohelm/deploy/config/control.yaml"]
  haptic_console:
    <<: *cohelm
    command: ["/opt/cohelm/build/bin/haptic_console", "--config", "/opt/cohelm/deploy/config/haptic_console.yaml"]
  recorder:
    <<: *cohelm
    command: ["/opt/cohelm/build/bin/recorder", "--config", "/opt/cohelm/deploy/config/recorder.yaml", "--out", "/opt/cohelm/runs/compose"]
    volumes:
      - ../runs:/opt/cohelm/runs
