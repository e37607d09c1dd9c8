<?xml version="1.0" encoding="UTF-8"?>
<!DOCTYPE behaviour SYSTEM "../../archangel.dtd">
<!--
  GoBackHome (thesis 4.3.4): wait behind the centre line for the next ball, facing their goal.
  Goal Scoring change No. 2: besides "the ball is in the goal", it also applies when the ball is
  found but off the field, and when the ball is not found at all. The home position is drawn.
  The ball is "in the goal" when its centre is past the goal line (x > 2740) within the 650 mm mouth.
-->
<behaviour name="goBackHome" minExecMicroSecs="300000">
  <init/>
  <draw_env>
    <pen colour="blue"/>
    <rect x="980" y="740" width="40" height="40"/>
  </draw_env>
  <reward value="1"/>
  <applicability>
    <condition>
      <ball>
        <within_rect x="2741" y="435" width="200" height="650"/>
        <add value="0.9"/>
      </ball>
    </condition>
    <!-- change No. 2: found, but not on the field -->
    <condition>
      <ball isFound="true">
        <not_within_rect x="0" y="0" width="2740" height="1520"/>
        <add value="0.9"/>
      </ball>
    </condition>
    <!-- change No. 2: not found anywhere -->
    <condition>
      <ball isFound="false">
        <add value="0.9"/>
      </ball>
    </condition>
  </applicability>
  <execute>
    <goto within="50">
      <control_command avoidBall="true"/>
      <absolute_position x="1000" y="760" orientation="0"/>
    </goto>
  </execute>
</behaviour>
