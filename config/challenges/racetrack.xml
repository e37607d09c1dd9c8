<?xml version="1.0" encoding="UTF-8"?>
<!-- Racetrack (thesis 4.1, 4.3.1): laps around a central island; entering it is a corner cut.
     The checkpoints are the behaviour's states (behaviours/library/racetrack). -->
<archangel>
  <include file="../defaults.xml"/>
  <behaviours path="../../behaviours/library/racetrack"/>
  <robot name="racer" team="blue" id="0" kind="lego" root="raceTrack" x="400" y="300" orientation="0">
    <link type="sim" interval_ms="10"/>
  </robot>
  <challenge name="racetrack" type="racetrack" seconds="120" checkpoint_radius="150">
    <island x="800" y="620" width="1140" height="280"/>
    <obstacle x="1370" y="170"/>
    <obstacle x="1370" y="1350"/>
    <checkpoint x="400" y="300"/>
    <checkpoint x="950" y="400"/>
    <checkpoint x="1790" y="400"/>
    <checkpoint x="2340" y="300"/>
    <checkpoint x="2340" y="1220"/>
    <checkpoint x="1790" y="1120"/>
    <checkpoint x="950" y="1120"/>
    <checkpoint x="400" y="1220"/>
  </challenge>
</archangel>
