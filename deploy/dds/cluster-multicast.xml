<?xml version="1.0" encoding="UTF-8"?>
<!--
  Cyclone DDS configuration for morphogrid on a network with multicast.
  Written by `morphogrid dds-config` (docs/deploy.md); write a new one rather than edit it.
  Every morphogrid process reads it: CYCLONEDDS_URI=file:///path/to/this.xml

  Discovery: multicast (SPDP group 239.255.0.1).
  Interface: eth0 (by name).
  Participant indices: 0-9 on each host: one per `morphogrid worker`,
  two for the coordinator, one per running status, watch or submit. One more process on a
  host fails to start, with Cyclone's "Failed to find a free participant index".
  Ports to open (UDP, domain 0): 7410-7429, and 7400-7401 (multicast).
  Datagrams: at most 1452 bytes (MTU 1500), so a batch of about 1 MiB travels as some 800
  fragments and a lost packet costs one fragment, not a whole IP-fragmented datagram.
  Receive buffer: up to 8MiB per socket where net.core.rmem_max allows it
  (sysctl net.core.rmem_max=8388608), room for several batches in flight.
  Lease: a participant silent for 2s is gone; its batches are re-issued to others.
-->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="eth0"/>
      </Interfaces>
      <AllowMulticast>true</AllowMulticast>
      <MaxMessageSize>1452B</MaxMessageSize>
      <MaxRexmitMessageSize>1452B</MaxRexmitMessageSize>
      <FragmentSize>1336B</FragmentSize>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>9</MaxAutoParticipantIndex>
      <LeaseDuration>2s</LeaseDuration>
      <SPDPInterval>0.5s</SPDPInterval>
    </Discovery>
    <Internal>
      <SocketReceiveBufferSize min="default" max="8MiB"/>
    </Internal>
    <Tracing>
      <Verbosity>warning</Verbosity>
      <OutputFile>stderr</OutputFile>
    </Tracing>
  </Domain>
</CycloneDDS>
