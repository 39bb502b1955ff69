# The Cyclone DDS configuration of every morphogrid pod, mounted at
# /etc/morphogrid/dds.xml and named by CYCLONEDDS_URI.
#
# Discovery is unicast: every pod sends its announcements (SPDP) to the
# one peer below, the coordinator pod's stable DNS name (StatefulSet pod
# morphogrid-coordinator-0 behind the headless Service
# morphogrid-coordinator, resolved through the pod's DNS search path). The
# coordinator needs no list of workers: it learns each worker from the
# worker's own announcement, which carries the worker pod's address, and
# answers it there. So workers can be added and removed at will.
#
# Written to match `morphogrid dds-config --peers
# morphogrid-coordinator-0.morphogrid-coordinator` (10 participants per
# pod, 2 s lease). The domain id is given on each command line (--domain).
apiVersion: v1
kind: ConfigMap
metadata:
  name: morphogrid-dds
  labels:
    app.kubernetes.io/name: morphogrid
data:
  dds.xml: |
    <?xml version="1.0" encoding="UTF-8"?>
    <CycloneDDS xmlns="https://cdds.io/config">
      <Domain Id="any">
        <General>
          <AllowMulticast>false</AllowMulticast>
          <MaxMessageSize>65500B</MaxMessageSize>
        </General>
        <Discovery>
          <ParticipantIndex>auto</ParticipantIndex>
          <MaxAutoParticipantIndex>9</MaxAutoParticipantIndex>
          <Peers>
            <Peer Address="morphogrid-coordinator-0.morphogrid-coordinator"/>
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
