# A fleet on one host, for docker compose and podman-compose (docs/deploy.md):
# mrmpd, three robots that wait for their plans (`mrmp robot`) and an
# operator that applies the demo workspace and plans the demo team through
# the daemon. One daemon, owning every workspace; more daemons shard the
# workspaces with `--owns` (docs/deploy.md); hot standby is issue 28.
#   MRMP_IMAGE=mrmp:latest podman-compose -f deploy/compose.yaml up
# Host networking: DDS discovery and data go straight to the host's
# interfaces. DDS settings come from the environment; the defaults join the
# LAN profile on eth0. On one machine (tests/container/run.sh):
#   CYCLONEDDS_URI=file:///usr/local/share/mrmp/cyclonedds-loopback.xml
x-dds: &dds
  CYCLONEDDS_URI: ${CYCLONEDDS_URI:-file:///usr/local/share/mrmp/cyclonedds-lan.xml}
  MRMP_DDS_DOMAIN: ${MRMP_DDS_DOMAIN:-0}
  MRMP_DDS_TAG: ${MRMP_DDS_TAG}
  MRMP_SERVER_ID: ${MRMP_SERVER_ID:-mrmpd-a}
  MRMP_DDS_INTERFACE: ${MRMP_DDS_INTERFACE:-eth0}
  MRMP_DDS_PEER_1: ${MRMP_DDS_PEER_1:-localhost}
  MRMP_DDS_PEER_2: ${MRMP_DDS_PEER_2:-localhost}

x-client: &client
  image: ${MRMP_IMAGE:-mrmp:latest}
  network_mode: host
  entrypoint: ["mrmp"]
  volumes:
    - ${MRMP_OUT:-./out}:/out

services:
  mrmpd:
    image: ${MRMP_IMAGE:-mrmp:latest}
    network_mode: host
    environment: *dds
    volumes:
      - mrmp-state:/var/lib/mrmp

  robot-shuttle-1:
    <<: *client
    environment: *dds
    command: [robot, --workspace, demo-warehouse, --id, shuttle-1, --no-goal,
              --timeout, "120", --out, /out/shuttle-1.plan.json]
  robot-agv-1:
    <<: *client
    environment: *dds
    command: [robot, --workspace, demo-warehouse, --id, agv-1, --no-goal,
              --timeout, "120", --out, /out/agv-1.plan.json]
  robot-drone-1:
    <<: *client
    environment: *dds
    command: [robot, --workspace, demo-warehouse, --id, drone-1, --no-goal,
              --timeout, "120", --out, /out/drone-1.plan.json]

  operator:
    <<: *client
    environment: *dds
    entrypoint: ["/bin/sh", "-c"]
    command:
      - >-
        mrmp health --server-id "$${MRMP_SERVER_ID:-mrmpd-a}" --timeout 60 &&
        mrmp plan /usr/local/share/mrmp/examples/demo.yaml --no-progress --out /out/demo.plan.json &&
        mrmp validate /usr/local/share/mrmp/examples/demo.yaml /out/demo.plan.json

volumes:
  mrmp-state:
