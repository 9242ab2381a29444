<?xml version="1.0" encoding="UTF-8" ?>
<!-- UDPv4 only: for monitors on other machines (docs/telemetry.md). -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>ddmr_udp</transport_id>
        <type>UDPv4</type>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="ddmr_participant">
      <rtps>
        <name>ddmr</name>
        <userTransports>
          <transport_id>ddmr_udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>
  </profiles>
</dds>
