<?xml version="1.0" encoding="UTF-8"?>
<!--
  DDS Security governance of a morphogrid cluster (docs/security.md). It is
  signed by the cluster's CA (morphogrid-pki.sh init) and the same signed
  copy goes into every identity directory.

  - No unauthenticated participant: a participant without an identity
    from the cluster's CA is not matched with any endpoint, its discovery
    data is dropped unparsed.
  - Join access control: a participant needs permissions signed by the CA.
  - Discovery (SEDP), liveliness and participant messages: encrypted.
  - Read and write access control on every topic: each identity's
    permissions list what it may publish and subscribe to.
  - Batches and results (genomes, fitness): payload encrypted (AES-GCM,
    which authenticates it) and every submessage signed.
  - Every other topic: submessages signed, so no one on the network can
    inject or alter a status, promotion, submission or cancel; payloads
    in clear (statuses are for every observer).
-->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains>
        <id_range><min>0</min><max>230</max></id_range>
      </domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>NONE</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>mg_batch*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>SIGN</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>SIGN</metadata_protection_kind>
          <data_protection_kind>NONE</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
