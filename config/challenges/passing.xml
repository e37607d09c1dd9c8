<?xml version="1.0" encoding="UTF-8"?>
<!-- Passing (thesis 4.1, 4.3.5): two robots, one on each half; a robot that receives the ball must
     dribble it into the other quadrant of its half before passing it back. -->
<archangel>
  <include file="../defaults.xml"/>
  <behaviours path="../../behaviours/library/passing"/>
  <robot name="robot1" team="blue" id="0" kind="lego" root="robot1Passing" x="300" y="1200" orientation="0">
    <link type="sim" interval_ms="10"/>
  </robot>
  <robot name="robot2" team="blue" id="1" kind="lego" root="robot2Passing" x="2440" y="320" orientation="180">
    <link type="sim" interval_ms="10"/>
  </robot>
  <challenge name="passing" type="passing" seconds="300">
    <ball x="700" y="1000"/>
    <passing_side robot="robot1">
      <half x="0" y="0" width="1370" height="1520"/>
      <dribble_quadrant x="0" y="0" width="1370" height="600"/>
    </passing_side>
    <passing_side robot="robot2">
      <half x="1370" y="0" width="1370" height="1520"/>
      <dribble_quadrant x="1370" y="920" width="1370" height="600"/>
    </passing_side>
  </challenge>
</archangel>
