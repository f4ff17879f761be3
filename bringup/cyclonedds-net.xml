<?xml version="1.0" encoding="UTF-8"?>
<!-- exgrasp's Cyclone DDS configuration for more than one computer: a real interface,
     discovery by unicast to named peers (no multicast is assumed: many networks, and
     every veth and VPN, drop it). Every exgrasp process uses it, with the peers added,
     when EXG_PEERS is set and CYCLONEDDS_URI is not:
       EXG_PEERS=10.0.0.1,10.0.0.2 EXG_INTERFACE=eth0 exg launch bringup/demo.yaml ...
     EXG_PEERS lists every host of the cell, this one included (its own processes find
     each other through it too); EXG_INTERFACE is optional (Cyclone picks the first
     interface that is up otherwise). `exg doctor` prints the configuration in use.
     For another DDS program (ddsperf), compose the same by hand:
       CYCLONEDDS_URI='file://.../cyclonedds-net.xml,<General><Interfaces><NetworkInterface name="eth0"/></Interfaces></General><Discovery><Peers><Peer address="10.0.0.1"/><Peer address="10.0.0.2"/></Peers></Discovery>'
     The rest is bringup/cyclonedds.xml's, for the same reasons. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <EnableTopicDiscoveryEndpoints>true</EnableTopicDiscoveryEndpoints>
      <MaxAutoParticipantIndex>60</MaxAutoParticipantIndex>
      <LeaseDuration>3 s</LeaseDuration>
    </Discovery>
    <Tracing>
      <Verbosity>warning</Verbosity>
    </Tracing>
  </Domain>
</CycloneDDS>
