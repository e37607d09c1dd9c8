<?xml version="1.0" encoding="UTF-8"?>
<!-- Treasure hunt (thesis 4.1, 4.3.2): five treasures placed at random for the seed; the robot
     must stay five seconds on each. Vision reports the treasures as obstacles; they are not solid. -->
<archangel>
  <include file="../defaults.xml"/>
  <behaviours path="../../behaviours/library/treasure_hunt/treasureHunt.xml"/>
  <behaviours path="../../behaviours/library/treasure_hunt/treasureHuntTurn.xml"/>
  <behaviours path="../../behaviours/library/treasure_hunt/treasureHuntChase.xml"/>
  <robot name="hunter" team="blue" id="0" kind="lego" root="treasureHunt" x="200" y="760" orientation="0">
    <link type="sim" interval_ms="10"/>
  </robot>
  <challenge name="treasure_hunt" type="treasure_hunt" seconds="180">
    <treasures count="5" x="250" y="200" width="2240" height="1120" min_separation="400" radius="100" dwell_ms="5000"/>
  </challenge>
</archangel>
