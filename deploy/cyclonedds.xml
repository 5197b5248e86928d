<?xml version="1.0" encoding="UTF-8"?>
<!-- Cyclone DDS on loopback only: export CYCLONEDDS_URI=file://$PWD/deploy/cyclonedds.xml
     Unicast discovery among participants on this machine; nothing leaves it. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="lo"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>40</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
