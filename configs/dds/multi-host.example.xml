<?xml version="1.0" encoding="UTF-8"?>
<!-- RAGMOP across machines: copy this file to every host, set NetworkInterface to
     THIS host's address on the network the hosts share, and list every host of the
     study (coordinator, worker hosts, the machine you run `ragmop submit` on) as a
     Peer. Multicast stays off: discovery is unicast to exactly these addresses.
     Pass it with the dds-config option of ragmop-coordinator, ragmop-worker and
     ragmop submit, watch, workers, cases (or CYCLONEDDS_URI=file:///path/FILE).
     Ports: UDP 7400 + 250 x domain + 10..(10 + 2 x MaxAutoParticipantIndex + 1) must be
     open between the hosts (domain 0: 7410-7475). -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface address="192.0.2.10"/>   <!-- this host (edit) -->
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>32</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="192.0.2.10"/>   <!-- coordinator host (edit) -->
        <Peer address="192.0.2.11"/>   <!-- worker host 1 (edit) -->
        <Peer address="192.0.2.12"/>   <!-- worker host 2 (edit) -->
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
