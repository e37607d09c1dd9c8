<?xml version="1.0" encoding="UTF-8"?>
<!-- Obstacle run (thesis 4.1, 4.3.3): run between the end zones as often as possible, avoiding
     obstacles placed at random for the seed; with change No. 2 the robot waits 5 s in each zone. -->
<archangel>
  <include file="../defaults.xml"/>
  <behaviours path="../../behaviours/library/obstacle_run"/>
  <robot name="runner" team="blue" id="0" kind="lego" root="obstacleRun" x="110" y="760" orientation="0">
    <link type="sim" interval_ms="10"/>
  </robot>
  <challenge name="obstacle_run" type="obstacle_run" seconds="120">
    <zone x="2520" y="260" width="220" height="1000"/>
    <zone x="0" y="260" width="220" height="1000"/>
    <random_obstacles count="6" x="550" y="250" width="1640" height="1020" min_separation="500"/>
  </challenge>
</archangel>
