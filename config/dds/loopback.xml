<?xml version="1.0" encoding="UTF-8" ?>
<!-- Loopback only (docs/telemetry.md): UDPv4 on 127.0.0.1 and nothing else, for peers
     restricted to the host (ROS_LOCALHOST_ONLY=1, a localhost-only Cyclone DDS or Fast DDS).
     Without it ddmr advertises only its external addresses, which such a peer never reaches.
     Discovery: multicast through the loopback interface, and unicast to the well-known
     ports of participants 0..4 on 127.0.0.1 for peers that do not do multicast there. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>ddmr_loopback</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="ddmr_participant">
      <rtps>
        <name>ddmr</name>
        <builtin>
          <initialPeersList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </initialPeersList>
        </builtin>
        <userTransports>
          <transport_id>ddmr_loopback</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>
  </profiles>
</dds>
