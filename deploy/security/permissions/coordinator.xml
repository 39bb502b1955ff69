<?xml version="1.0" encoding="UTF-8"?>
<!--
  Role coordinator: the cluster's hub. It publishes batches into every
  worker's partition, statuses, promotions and replies, and reads worker
  statuses, results, submissions and cancels. `morphogrid run`'s local
  workers use the run's own identity, so the role may also do what a
  worker does.
  morphogrid-pki.sh fills in @SUBJECT@, @NOT_BEFORE@, @NOT_AFTER@ and
  @NAME@, then signs the result with the cluster's CA (docs/security.md).
-->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="@NAME@">
      <subject_name>@SUBJECT@</subject_name>
      <validity>
        <not_before>@NOT_BEFORE@</not_before>
        <not_after>@NOT_AFTER@</not_after>
      </validity>
      <allow_rule>
        <domains>
          <id_range><min>0</min><max>230</max></id_range>
        </domains>
        <publish>
          <topics><topic>mg_*</topic></topics>
          <partitions><partition>*</partition></partitions>
        </publish>
        <subscribe>
          <topics><topic>mg_*</topic></topics>
          <partitions><partition>*</partition></partitions>
        </subscribe>
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
