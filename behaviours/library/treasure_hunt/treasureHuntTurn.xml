<?xml version="1.0" encoding="UTF-8"?>
<!DOCTYPE behaviour SYSTEM "../../archangel.dtd">
<!--
  Figure 4.15, after Treasure Hunt change No. 1: applicable within 50 mm of the closest treasure,
  runs for at least five seconds, and restarts its FSA each time it is selected again.
  stateTurn1 turns on the spot towards the treasure and only moves on to stateMark while the robot
  is truly on it, so no treasure is marked before the robot has visited it; stateTurn2 is the end
  state for the rest of the five seconds.

  One reading is made explicit here: the challenge asks the robot to signal "I am on the treasure"
  by staying five seconds on it, so stateTurn1 lasts five seconds (minExecMicroSecs) and the mark
  comes after the dwell. With the figure's timing (mark on arrival, then wait) a treasure would be
  marked before the robot had stayed on it.
-->
<behaviour name="treasureHuntTurn" minExecMicroSecs="5000000">
  <init/>
  <reward value="1"/>
  <applicability>
    <condition>
      <robot within="50">
        <reference_position reference="closestTarget"/>
        <add value="0.8"/>
      </robot>
    </condition>
  </applicability>
  <execute initialState="stateTurn1" autoResetFSM="true">
    <state name="stateTurn1" minExecMicroSecs="5000000">
      <turn direction="towards">
        <reference_position reference="closestTarget"/>
      </turn>
      <next_state name="stateMark">
        <condition>
          <robot within="50">
            <reference_position reference="closestTarget"/>
          </robot>
        </condition>
      </next_state>
    </state>
    <state name="stateMark">
      <mark_complete target="closestTarget"/>
      <next_state name="stateTurn2">
        <condition met="1"/>
      </next_state>
    </state>
    <state name="stateTurn2">
      <turn direction="towards">
        <reference_position reference="closestTarget"/>
      </turn>
      <next_state name="stateTurn2">
        <condition met="1"/>
      </next_state>
    </state>
  </execute>
</behaviour>
