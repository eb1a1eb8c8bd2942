<?xml version="1.0" encoding="UTF-8"?>
<!-- DDS configuration for docker/compose.yaml: each container's eth0 on the private
     compose network (never an interface Cyclone picks itself), multicast off, unicast
     discovery. Workers find the coordinator by its service name; the coordinator
     learns each worker's address from the worker's own announcement, so
     scaling the worker service needs no edit here. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="eth0"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>32</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="coordinator"/>
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
