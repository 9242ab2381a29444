<?xml version="1.0" encoding="UTF-8" ?>
<!-- Shared memory for data between processes on the robot, UDPv4 for discovery and for
     monitors elsewhere (docs/telemetry.md). -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>ddmr_shm</transport_id>
        <type>SHM</type>
        <segment_size>2097152</segment_size>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>ddmr_udp</transport_id>
        <type>UDPv4</type>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="ddmr_participant">
      <rtps>
        <name>ddmr</name>
        <userTransports>
          <transport_id>ddmr_shm</transport_id>
          <transport_id>ddmr_udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>
  </profiles>
</dds>
