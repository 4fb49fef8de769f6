<?xml version="1.0" encoding="UTF-8"?>
<!-- LAN profile for real fleets: one interface, unicast discovery to listed peers.
       MRMP_DDS_INTERFACE          network interface name or address (required), e.g. eth0
       MRMP_DDS_PEER_1..4          peer host names or addresses (unused ones default to localhost)
       MRMP_DDS_DOMAIN             domain id (default 0)
       MRMP_DDS_TAG                discovery tag (default empty)
       MRMP_DDS_MAX_PARTICIPANTS   highest auto participant index probed (default 120)
       MRMP_DDS_MULTICAST          true to allow multicast on that interface (default false)
     Use: CYCLONEDDS_URI=file:///etc/mrmp/cyclonedds-lan.xml -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="${MRMP_DDS_DOMAIN:-0}">
    <General>
      <Interfaces>
        <NetworkInterface name="${MRMP_DDS_INTERFACE}"/>
      </Interfaces>
      <AllowMulticast>${MRMP_DDS_MULTICAST:-false}</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>${MRMP_DDS_MAX_PARTICIPANTS:-120}</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="${MRMP_DDS_PEER_1:-localhost}"/>
        <Peer address="${MRMP_DDS_PEER_2:-localhost}"/>
        <Peer address="${MRMP_DDS_PEER_3:-localhost}"/>
        <Peer address="${MRMP_DDS_PEER_4:-localhost}"/>
      </Peers>
      <Tag>${MRMP_DDS_TAG:-}</Tag>
    </Discovery>
  </Domain>
</CycloneDDS>
