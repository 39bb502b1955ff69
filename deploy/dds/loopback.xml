<?xml version="1.0" encoding="UTF-8"?>
<!--
  Cyclone DDS configuration for tests, CI and single-machine runs: loopback
  only. Nothing is sent to a multicast group or to any address but 127.0.0.1.
  Use it with CYCLONEDDS_URI=file://<repo>/deploy/dds/loopback.xml and give
  every test its own domain id (the Domain element applies to any id).

  Leases: a participant that stops (SIGKILL, SIGSTOP, a pulled cable) is
  declared gone 2 s after its last sign of life; its readers are then
  unmatched, so a reliable writer to them never waits longer than that
  (the default lease is 10 s). SPDP is re-sent every 0.5 s so a participant
  that comes back (SIGCONT) is rediscovered quickly.
-->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="lo"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
      <!-- Batches are up to ~1 MiB: larger datagrams mean fewer fragments. -->
      <MaxMessageSize>65500B</MaxMessageSize>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>100</MaxAutoParticipantIndex>
      <Peers>
        <Peer Address="127.0.0.1"/>
      </Peers>
      <LeaseDuration>2s</LeaseDuration>
      <SPDPInterval>0.5s</SPDPInterval>
    </Discovery>
    <Tracing>
      <Verbosity>warning</Verbosity>
      <OutputFile>stderr</OutputFile>
    </Tracing>
  </Domain>
</CycloneDDS>
