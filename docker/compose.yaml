# The harness as containers: two servers sharing one fleet, a client that spawns into it, an
# external controller process and a recorder, all from the runtime image (docker/README.md).
#   SLEIGH_DOMAIN=0 docker-compose -f docker/compose.yaml up      # or: docker compose ...
#   docker-compose -f docker/compose.yaml down
# SLEIGH_IMAGE: the runtime image (default sleigh). SLEIGH_DOMAIN: the DDS domain, 0..230
# (default 0). The servers are named sleigh-a and sleigh-b, so run one scenario per domain.
# Both fleets run at 10x real time (compose/server-*.json): the controller settles in seconds.
#
# Network: host networking. Every DDS process here uses the image's loopback-only Cyclone
# config (CYCLONEDDS_URI=/etc/sleigh/cyclonedds-loopback.xml): discovery is unicast to
# 127.0.0.1, so the containers see each other, and nothing else, on the host's loopback. No
# bridge is needed or made. Across hosts, give every container a user-defined network and mount
# a Cyclone config for its interface with the peers' addresses (docker/README.md, "Networks").
x-sleigh: &sleigh
  image: ${SLEIGH_IMAGE:-sleigh}
  network_mode: host
  environment:
    SLEIGH_DOMAIN: ${SLEIGH_DOMAIN:-0}

services:
  server-a:
    <<: *sleigh
    command: ["--domain", "${SLEIGH_DOMAIN:-0}", "--name", "sleigh-a", "--config", "/etc/sleigh/compose/server-a.json"]
    volumes: ["./compose/server-a.json:/etc/sleigh/compose/server-a.json:ro"]
    healthcheck: &healthy
      # Healthy when this server's ServerInfo is on sleigh/servers (sleighctl exits 22 if not).
      test: ["CMD", "sleighctl", "--domain", "${SLEIGH_DOMAIN:-0}", "--server", "sleigh-a", "--timeout", "2", "server"]
      interval: 2s
      timeout: 5s
      retries: 15

  # The second server: one fleet across both (list, echo and watch show every server's instances).
  server-b:
    <<: *sleigh
    command: ["--domain", "${SLEIGH_DOMAIN:-0}", "--name", "sleigh-b", "--config", "/etc/sleigh/compose/server-b.json"]
    volumes: ["./compose/server-b.json:/etc/sleigh/compose/server-b.json:ro"]
    healthcheck:
      <<: *healthy
      test: ["CMD", "sleighctl", "--domain", "${SLEIGH_DOMAIN:-0}", "--server", "sleigh-b", "--timeout", "2", "server"]

  # A client that spawns: 'ext' on sleigh-b for the external controller, 'spawned' with a
  # server-side goal on the least loaded server; then prints the whole fleet and exits.
  client:
    <<: *sleigh
    entrypoint: ["sh", "-c"]
    command:
      - >-
        sleighctl --domain "$$SLEIGH_DOMAIN" spawn viscous --id ext --on sleigh-b &&
        sleighctl --domain "$$SLEIGH_DOMAIN" spawn viscous --id spawned --goal speed:v=0.25 &&
        sleighctl --domain "$$SLEIGH_DOMAIN" list
    depends_on:
      server-a: {condition: service_healthy}
      server-b: {condition: service_healthy}

  # An external controller in its own container: the speed + heading law on 'ext' over
  # sleigh/torque; a JSON report line every 2 s (measured_speed, speed_error, ...).
  controller:
    <<: *sleigh
    entrypoint: ["sleigh-speed-controller"]
    command: ["--domain", "${SLEIGH_DOMAIN:-0}", "--id", "ext", "--goal", "speed:v=${SLEIGH_GOAL_SPEED:-0.2}", "--report", "2"]
    depends_on:
      client: {condition: service_completed_successfully}

  # The recorder: every instance's states as CSV on its log, for now. sleigh-record (being
  # written) slots in here: entrypoint ["sleigh-record"], the same domain, and a volume for the
  # files it writes.
  recorder:
    <<: *sleigh
    entrypoint: ["sleighctl", "--domain", "${SLEIGH_DOMAIN:-0}"]
    command: ["echo", "--all", "--format", "csv"]
    depends_on:
      server-a: {condition: service_healthy}
      server-b: {condition: service_healthy}
