<!-- Large platoons (DESIGN.md s8): unicast discovery on loopback probes every
     participant index and takes > 30 s for 100 vehicles. Inside a network
     namespace of the run's own (lo up, multicast on) multicast discovery on
     that private loopback is fast and cannot reach anything else. Multicast
     only for participant discovery (spdp): data multicast would hand every
     RxFrame to all 100 processes. The default heartbeat interval (100 ms),
     not the small-platoon 10 ms: with 100 participants, discovery writers
     heartbeating every 10 ms to every peer saturate both cores. -->
<CycloneDDS>
  <Domain Id="any">
    <General>
      <Interfaces><NetworkInterface name="lo" multicast="true"/></Interfaces>
      <AllowMulticast>spdp</AllowMulticast>
    </General>
    <Discovery><ParticipantIndex>none</ParticipantIndex></Discovery>
  </Domain>
</CycloneDDS>
