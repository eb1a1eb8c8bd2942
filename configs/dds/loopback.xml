<?xml version="1.0" encoding="UTF-8"?>
<!-- RAGMOP default DDS configuration (architecture.md §5, network rule): loopback only,
     no multicast, unicast discovery of peers on 127.0.0.1 only. Every ragmop program
     uses this unless a dds-config option or CYCLONEDDS_URI says otherwise (it is also
     compiled into the programs). Domain Id="any": the domain id is the program's
     (0, or RAGMOP_DDS_DOMAIN).
     MaxAutoParticipantIndex 250: room for 251 indexed participants on one host (the
     coordinator, workers, Python clients); the ragmop command-line clients add a
     ParticipantIndex none section (transport DomainOptions::ephemeral_port): they take an
     ephemeral port, still announce themselves to every indexed port, and so are found by
     the services but never by each other. The highest
     index's ports (7400 + 250*230 + 10 + 2*250 + 1 = 65411) still fit for domain 230;
     an index above 119 shares ports with the next domain's low indices, which is safe:
     Cyclone ignores a participant announcing another domain id ("mismatching domain"). -->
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
      <MaxAutoParticipantIndex>250</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
