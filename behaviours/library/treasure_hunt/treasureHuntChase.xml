<?xml version="1.0" encoding="UTF-8"?>
<!DOCTYPE behaviour SYSTEM "../../archangel.dtd">
<!--
  Figure 4.14: applicable while the robot is more than 50 mm from the closest unvisited treasure;
  drives there with a 40 mm tolerance. The treasures are not real obstacles, so their repelling
  force is switched off for this goto (thesis 4.3.2: "the repelling force of the obstacles were
  turned off").
-->
<behaviour name="treasureHuntChase">
  <init/>
  <reward value="1"/>
  <applicability>
    <condition>
      <robot fartherThan="50">
        <reference_position reference="closestTarget"/>
        <add value="0.8"/>
      </robot>
    </condition>
  </applicability>
  <execute>
    <goto within="40">
      <control_command avoidObstacles="false"/>
      <reference_position reference="closestTarget"/>
    </goto>
  </execute>
</behaviour>
