<?xml version="1.0" encoding="UTF-8"?>
<!-- exgrasp's Cyclone DDS configuration: one machine, loopback only.
     `lo` has no multicast, so discovery is unicast to participant indices on
     localhost; the default MaxAutoParticipantIndex (9) would make the tenth process
     fail, so it is raised. The domain id comes from EXG_DOMAIN (default 0) and is
     passed by the runtime to dds_create_participant; "any" applies this to all. -->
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
      <MaxAutoParticipantIndex>60</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
    </Discovery>
    <Tracing>
      <Verbosity>warning</Verbosity>
    </Tracing>
  </Domain>
</CycloneDDS>
