<?xml version="1.0" encoding="UTF-8"?>
<!-- The vehicle's companion computer (BlueROV2: Raspberry Pi / Jetson on the tether).
     Talks to the surface over the tether's Ethernet only; unicast discovery to the surface
     machine, because tether bridges often drop multicast. Environment: SURFACE_IP (the surface
     machine), COHELM_TETHER_IF (the tether's interface: eth0, end0, enp1s0, ...). -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="${COHELM_TETHER_IF:-eth0}" priority="default" multicast="false"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
      <MaxMessageSize>65500B</MaxMessageSize>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>20</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="${SURFACE_IP:-192.168.2.1}"/>
        <Peer address="127.0.0.1"/>
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
