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
      <!-- Large samples (a fused cloud is ~450 KB) in 64 kB datagrams rather than
           Cyclone's default 14.7 kB messages of 1344 B fragments: a 4 MiB sample is
           65 datagrams instead of 3121. `lo`'s MTU is 64 KiB, so IP fragments
           nothing (cyclonedds-net.xml, for real interfaces, keeps the defaults). -->
      <MaxMessageSize>65500B</MaxMessageSize>
      <FragmentSize>65000B</FragmentSize>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <!-- Topics are announced in discovery too (DCPSTopic), so that `exg topic hz|bw`
           can make a reader for a type exgrasp does not know (ddsperf's) from the
           type information its writer announces. -->
      <EnableTopicDiscoveryEndpoints>true</EnableTopicDiscoveryEndpoints>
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
      <!-- Socket buffers up to what the kernel allows without changing its settings
           (net.core.rmem_max and wmem_max, 4 MiB here): a large sample's datagrams
           fit instead of overflowing and waiting for a heartbeat and a NACK. -->
      <SocketReceiveBufferSize min="default" max="4MiB"/>
      <SocketSendBufferSize min="default" max="4MiB"/>
    </Internal>
    <Tracing>
      <Verbosity>warning</Verbosity>
    </Tracing>
  </Domain>
</CycloneDDS>
