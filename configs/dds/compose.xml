<?xml version="1.0" encoding="UTF-8"?>
<!-- DDS configuration for docker/compose.yaml: each container's eth0 on the private
     compose network (never an interface Cyclone picks itself), multicast off, unicast
     discovery. Workers find the coordinator by its service name; the coordinator
     learns each worker's address from the worker's own announcement, so
     scaling the worker service needs no edit here. A client started later in the
     coordinator's container (`exec coordinator ragmop workers`) only hears of the
     workers from their periodic announcements to the coordinator's address: every
     second (SPDPInterval; Cyclone's default is 30 s), so a 2 s listen sees them all. -->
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
      <SPDPInterval>1s</SPDPInterval>
      <Peers>
        <Peer address="coordinator"/>
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
