<?xml version="1.0" encoding="UTF-8"?>
<!-- RAGMOP default DDS configuration (architecture.md §5, network rule): loopback only,
     no multicast, unicast discovery of peers on 127.0.0.1 only. Every ragmop program
     uses this unless a dds-config option or CYCLONEDDS_URI says otherwise (it is also
     compiled into the programs). Domain Id="any": the domain id is the program's
     (0, or RAGMOP_DDS_DOMAIN). -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface address="127.0.0.1"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
      <EnableMulticastLoopback>false</EnableMulticastLoopback>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>32</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
