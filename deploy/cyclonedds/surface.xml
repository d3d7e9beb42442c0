<?xml version="1.0" encoding="UTF-8"?>
<!-- The surface (topside) machine: camera_source (the H.264 camera, with the mavlink backend), vision,
     control, haptic console, recorder, trial.
     Unicast discovery to the vehicle (BlueROV2 default companion address) and to local peers. -->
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
        <Peer address="${VEHICLE_IP:-192.168.2.2}"/>
        <Peer address="127.0.0.1"/>
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
