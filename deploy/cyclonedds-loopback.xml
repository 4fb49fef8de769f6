<?xml version="1.0" encoding="UTF-8"?>
<!-- Loopback profile: every DDS participant of tests, demos, benchmarks and CI.
     Traffic stays on `lo`: no multicast, unicast discovery to 127.0.0.1 only.
       MRMP_DDS_DOMAIN             domain id (default 0); give each test its own
       MRMP_DDS_TAG                discovery tag (default empty); another way to keep runs apart
       MRMP_DDS_MAX_PARTICIPANTS   highest auto participant index probed (default 120)
     Use: CYCLONEDDS_URI=file://$PWD/deploy/cyclonedds-loopback.xml -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="${MRMP_DDS_DOMAIN:-0}">
    <General>
      <Interfaces>
        <NetworkInterface name="lo"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
      <MaxMessageSize>65500B</MaxMessageSize>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>${MRMP_DDS_MAX_PARTICIPANTS:-120}</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
      <Tag>${MRMP_DDS_TAG:-}</Tag>
    </Discovery>
  </Domain>
</CycloneDDS>
