<?xml version="1.0" encoding="UTF-8"?>
<!-- bringup/cyclonedds.xml with Cyclone's iceoryx shared-memory transport on, for bench/dds.sh
     (iox-roudi must be running). bringup/cyclonedds.xml says why the rest is as it is. -->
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
    <SharedMemory><Enable>true</Enable><LogLevel>warn</LogLevel></SharedMemory>
    <Tracing>
      <Verbosity>warning</Verbosity>
    </Tracing>
  </Domain>
</CycloneDDS>
