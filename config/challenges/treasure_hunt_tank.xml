<?xml version="1.0" encoding="UTF-8"?>
<!-- Treasure hunt with an IR tank (Treasure Hunt change No. 2): the tank cannot turn on the spot,
     so on a treasure it does not move at all (root treasureHuntTank). -->
<archangel>
  <include file="treasure_hunt.xml"/>
  <behaviours replace="true" path="../../behaviours/library/treasure_hunt/treasureHuntTank.xml"/>
  <behaviours path="../../behaviours/library/treasure_hunt/treasureHuntChase.xml"/>
  <robot name="hunter" kind="tank" root="treasureHuntTank"/>
</archangel>
