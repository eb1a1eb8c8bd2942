# A coordinator and any number of workers on one private compose network:
#   docker compose -f docker/compose.yaml up -d --build --scale worker=4
#   docker compose -f docker/compose.yaml exec coordinator \
#       ragmop submit /src/configs/cases/two-stage-demo.json --wait --out /results/demo
#   docker compose -f docker/compose.yaml exec coordinator ragmop workers
# DDS: configs/dds/compose.xml (eth0 of each container, multicast off, unicast
# discovery of the peer "coordinator" by service name; workers are learnt from their
# own announcements). The network is internal: no DDS traffic leaves it.
services:
  coordinator:
    build:
      context: ..
      dockerfile: docker/Dockerfile
    image: ragmop:local
    command: ["ragmop-coordinator", "--results", "/results", "--dds-config", "/src/configs/dds/compose.xml"]
    volumes:
      - results:/results
    networks: [ragmop]
    stop_signal: SIGTERM
  worker:
    image: ragmop:local
    depends_on: [coordinator]
    command: ["ragmop-worker", "--dds-config", "/src/configs/dds/compose.xml"]
    networks: [ragmop]
    stop_signal: SIGTERM
networks:
  ragmop:
    internal: true
volumes:
  results:
