# A coordinator and any number of workers on one private compose network
# (docker/test-containers.sh runs exactly this with podman-compose 1.0.3):
#   RAGMOP_WORKERS=3 podman-compose -f docker/compose.yaml up -d     (docker compose: same)
#   podman-compose -f docker/compose.yaml exec coordinator \
#       ragmop submit /src/configs/cases/two-stage-demo.json --wait --out /results/demo
#   podman-compose -f docker/compose.yaml exec coordinator ragmop workers
# RAGMOP_WORKERS (default 1) is the number of worker containers `up` starts
# (deploy.replicas). More workers later: `podman-compose ... run -d worker` per worker
# (README "With containers"), or `docker compose up -d --scale worker=N`.
# DDS: every container gets CYCLONEDDS_URI = configs/dds/compose.xml (eth0 of each
# container, multicast off, unicast discovery of the peer "coordinator" by service name;
# workers are learnt from their own announcements), so every program in it, `exec`'d
# clients included, uses it without a flag. The network is internal: no DDS traffic
# leaves it, and the host's own DDS programs (loopback) never see it.
x-dds-environment: &dds
  CYCLONEDDS_URI: file:///src/configs/dds/compose.xml
services:
  coordinator:
    build:
      context: ..
      dockerfile: docker/Dockerfile
    image: ragmop:local
    hostname: coordinator
    command: ["ragmop-coordinator", "--results", "/results"]
    environment: *dds
    volumes:
      - results:/results
    networks: [ragmop]
    stop_signal: SIGTERM
  worker:
    image: ragmop:local
    depends_on: [coordinator]
    command: ["ragmop-worker"]
    environment: *dds
    deploy:
      replicas: ${RAGMOP_WORKERS:-1}
    networks: [ragmop]
    stop_signal: SIGTERM
networks:
  ragmop:
    internal: true
volumes:
  results:
