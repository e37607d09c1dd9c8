<?xml version="1.0" encoding="UTF-8"?>
<!DOCTYPE behaviour SYSTEM "../../archangel.dtd">
<!--
  MoveBehindBallAndAim (thesis 4.3.4, Figure 4.23), made by Goal Scoring change No. 3 from the old
  MoveBehindBall and LineUpToKick behaviours. Runs at least 0.2 s so it does not oscillate.
  Applicable while the ball is found on the field and not in the goal (Goal Scoring change No. 1).
  GoBehind: drive around the ball (avoiding it, so the robot never pushes it away from the goal)
  to the point behind it on the line from their goal centre; Aim once within 50 mm of that point.
  Aim: turn towards the ball; back to GoBehind when more than 90 mm from the point. Aim also holds
  the set-up point while it turns (goto within 20 mm): a robot that entered Aim up to 50 mm short
  of the point would otherwise stay farther than KickForward's 180 mm from the ball and never kick.
-->
<behaviour name="moveBehindBallAndAim" minExecMicroSecs="200000">
  <init/>
  <reward value="1"/>
  <applicability>
    <condition>
      <ball isFound="true">
        <within_rect x="0" y="0" width="2740" height="1520"/>
        <add value="0.3"/>
      </ball>
      <ball>
        <not_within_rect x="2741" y="435" width="200" height="650"/>
      </ball>
    </condition>
  </applicability>
  <execute initialState="goBehind" autoResetFSM="true">
    <state name="goBehind">
      <goto>
        <control_command avoidBall="true"/>
        <relative_ref_focus_position offsetPos="behind" reference="World::ball" focusPoint="World::theirGoalCenter"/>
      </goto>
      <next_state name="aim">
        <condition>
          <robot within="50">
            <relative_ref_focus_position offsetPos="behind" reference="World::ball" focusPoint="World::theirGoalCenter"/>
          </robot>
        </condition>
      </next_state>
    </state>
    <state name="aim">
      <goto within="20">
        <control_command avoidBall="true"/>
        <relative_ref_focus_position offsetPos="behind" reference="World::ball" focusPoint="World::theirGoalCenter"/>
      </goto>
      <turn direction="towards">
        <reference_position reference="World::ball"/>
      </turn>
      <next_state name="goBehind">
        <condition>
          <robot fartherThan="90">
            <relative_ref_focus_position offsetPos="behind" reference="World::ball" focusPoint="World::theirGoalCenter"/>
          </robot>
        </condition>
      </next_state>
    </state>
  </execute>
</behaviour>
