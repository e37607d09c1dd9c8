<?xml version="1.0" encoding="UTF-8"?>
<!DOCTYPE behaviour SYSTEM "../../archangel.dtd">
<!--
  Obstacle run challenge (thesis 4.1, 4.3.3): run between the two end zones, avoiding the
  obstacles, as often as possible. Figure 4.17 gives RunToZone1; RunToZone2 mirrors it.

  Obstacle Run change No. 1: the zone's target point may be surrounded by obstacles, so a trigger
  also fires as soon as the robot is anywhere inside the end zone (a 220 x 1000 mm rectangle at
  each end of the field).
  Obstacle Run change No. 2 (Figure 4.20): the robot stays five seconds in each end zone before
  running back, holding its position (it keeps being commanded, so the Lego robots do not start
  wandering after three seconds without IR).
-->
<behaviour name="obstacleRun">
  <init/>
  <draw_env>
    <pen colour="green"/>
    <rect x="2520" y="260" width="220" height="1000"/>
    <rect x="0" y="260" width="220" height="1000"/>
  </draw_env>
  <reward value="1"/>
  <applicability value="1"/>
  <execute initialState="RunToZone1">
    <state name="RunToZone1">
      <goto>
        <control_command avoidBall="true"/>
        <absolute_position x="2640" y="760"/>
      </goto>
      <next_state name="AfterZone1Pause">
        <condition>
          <robot within="50">
            <absolute_position x="2640" y="760"/>
          </robot>
        </condition>
      </next_state>
      <!-- trigger if reach end zone 1 -->
      <trigger_set>
        <trigger_next_state targetName="AfterZone1Pause">
          <condition>
            <robot>
              <within_rect x="2520" y="260" width="220" height="1000"/>
            </robot>
          </condition>
        </trigger_next_state>
      </trigger_set>
    </state>
    <state name="AfterZone1Pause" minExecMicroSecs="5000000">
      <goto>
        <reference_position reference="World::self"/>
      </goto>
      <next_state name="RunToZone2">
        <condition met="true"/>
      </next_state>
    </state>
    <state name="RunToZone2">
      <goto>
        <control_command avoidBall="true"/>
        <absolute_position x="100" y="760"/>
      </goto>
      <next_state name="AfterZone2Pause">
        <condition>
          <robot within="50">
            <absolute_position x="100" y="760"/>
          </robot>
        </condition>
      </next_state>
      <!-- trigger if reach end zone 2 -->
      <trigger_set>
        <trigger_next_state targetName="AfterZone2Pause">
          <condition>
            <robot>
              <within_rect x="0" y="260" width="220" height="1000"/>
            </robot>
          </condition>
        </trigger_next_state>
      </trigger_set>
    </state>
    <state name="AfterZone2Pause" minExecMicroSecs="5000000">
      <goto>
        <reference_position reference="World::self"/>
      </goto>
      <next_state name="RunToZone1">
        <condition met="true"/>
      </next_state>
    </state>
  </execute>
</behaviour>
