<?xml version="1.0" encoding="UTF-8"?>
<!-- sleigh's Cyclone DDS 0.10 configuration: all DDS traffic stays on the loopback interface.
     Discovery is unicast to 127.0.0.1 (multicast off); every DDS process on the host takes its
     own participant index, so at most MaxAutoParticipantIndex processes per domain.
     Used by the demo, every test and the benchmarks: export CYCLONEDDS_URI=file://<this file>. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces><NetworkInterface name="lo" multicast="false"/></Interfaces>
      <AllowMulticast>false</AllowMulticast>
      <EnableMulticastLoopback>false</EnableMulticastLoopback>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>60</MaxAutoParticipantIndex>
      <Peers><Peer address="127.0.0.1"/></Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
