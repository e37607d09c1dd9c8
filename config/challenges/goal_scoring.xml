<?xml version="1.0" encoding="UTF-8"?>
<!-- Goal scoring (thesis 4.1, 4.3.4): as many goals on the empty net as possible. After each goal
     the ball is put at a random free spot after a second, as the person at the field did. -->
<archangel>
  <include file="../defaults.xml"/>
  <behaviours path="../../behaviours/library/goal_scoring"/>
  <robot name="striker" team="blue" id="0" kind="lego" root="shooting" x="1000" y="760" orientation="0">
    <link type="sim" interval_ms="10"/>
  </robot>
  <!-- stuck_ball_ms: a ball wedged in a corner for 20 s is put back by hand (counted in the score) -->
  <challenge name="goal_scoring" type="goal_scoring" seconds="300" replace_delay_ms="1000" stuck_ball_ms="20000">
    <ball x="1600" y="900"/>
    <ball_region x="400" y="250" width="1900" height="1020"/>
  </challenge>
</archangel>
