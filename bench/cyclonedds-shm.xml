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
      <MaxMessageSize>65500B</MaxMessageSize>
      <FragmentSize>65000B</FragmentSize>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>60</MaxAutoParticipantIndex>
      <!-- A process that dies without leaving (SIGKILL, a crash) stays matched
           until its lease runs out, and reliable writers to its readers block until
           then: 3 s rather than the default 10 s, shorter than a component takes to
           be respawned and restored. Every component's heartbeat (10 Hz) renews it. -->
      <LeaseDuration>3 s</LeaseDuration>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
    </Discovery>
    <Internal>
      <SocketReceiveBufferSize min="default" max="4MiB"/>
      <SocketSendBufferSize min="default" max="4MiB"/>
    </Internal>
    <SharedMemory><Enable>true</Enable><LogLevel>warn</LogLevel></SharedMemory>
    <Tracing>
      <Verbosity>warning</Verbosity>
    </Tracing>
  </Domain>
</CycloneDDS>
