<?xml version="1.0" encoding="UTF-8"?>
<!DOCTYPE behaviours SYSTEM "../../archangel.dtd">
<!--
  Goal scoring past a static goalkeeper (thesis 4.1: "additional constraints were imposed, such as
  a static goalkeeper"). The keeper stands in the middle of the mouth, so a shot at their goal
  centre hits it. This variant reuses goBackHome and kickForward from goal_scoring/ unchanged and
  replaces moveBehindBallAndAim by two set-ups, one per side of the keeper: the robot aims at the
  open part of the mouth on the ball's side (the keeper covers y = 670..850; with the ball's radius
  the open parts are y = 475..630 and 890..1045). The aim points are at the back of the net
  (x = 2900), so even for a ball on the goal line the set-up point lies on the field side of it.
  A keeper robot is avoided like any other robot.
  Run it with: archangel sim (challenge goal_scoring_keeper).
-->
<behaviours>
  <behaviour name="shootingPastKeeper">
    <behaviour_list>
      <behaviour_ref name="goBackHome"/>
      <behaviour_ref name="aimBesideKeeperLow"/>
      <behaviour_ref name="aimBesideKeeperHigh"/>
      <behaviour_ref name="kickForward"/>
    </behaviour_list>
    <reward value="1"/>
    <applicability/>
    <execute useBehaviourList="true"/>
  </behaviour>

  <!-- Set up behind the ball aimed at y = 555, between the keeper and the lower post; applicable
       while the ball is on the field, not in the goal, and on that side (y < 760). -->
  <behaviour name="aimBesideKeeperLow" minExecMicroSecs="200000">
    <init/>
    <reward value="1"/>
    <applicability>
      <condition>
        <ball isFound="true">
          <within_rect x="0" y="0" width="2740" height="760"/>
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
          <relative_abs_focus_position offsetPos="behind" reference="World::ball" focusPoint.x="2900" focusPoint.y="555"/>
        </goto>
        <next_state name="aim">
          <condition>
            <robot within="50">
              <relative_abs_focus_position offsetPos="behind" reference="World::ball" focusPoint.x="2900" focusPoint.y="555"/>
            </robot>
          </condition>
        </next_state>
      </state>
      <!-- Aim, but not for ever: near a corner no set-up gives a shot, so after 1.5 s the robot
           nudges the ball to change the situation. Off the set-up point: set up again. -->
      <state name="aim" maxExecMicroSecs="1500000">
        <goto within="20">
          <control_command avoidBall="true"/>
          <relative_abs_focus_position offsetPos="behind" reference="World::ball" focusPoint.x="2900" focusPoint.y="555"/>
        </goto>
        <turn direction="towards">
          <reference_position reference="World::ball"/>
        </turn>
        <next_state name="nudge"/>
        <trigger_set>
          <trigger_next_state targetName="goBehind">
            <condition>
              <robot fartherThan="90">
                <relative_abs_focus_position offsetPos="behind" reference="World::ball" focusPoint.x="2900" focusPoint.y="555"/>
              </robot>
            </condition>
          </trigger_next_state>
        </trigger_set>
      </state>
      <state name="nudge" minExecMicroSecs="300000">
        <kick type="forward"/>
        <next_state name="goBehind">
          <condition met="true"/>
        </next_state>
      </state>
    </execute>
  </behaviour>

  <!-- Set up behind the ball aimed at y = 965, between the keeper and the upper post; applicable
       while the ball is on the field, not in the goal, and on that side (y >= 760). -->
  <behaviour name="aimBesideKeeperHigh" minExecMicroSecs="200000">
    <init/>
    <reward value="1"/>
    <applicability>
      <condition>
        <ball isFound="true">
          <within_rect x="0" y="760" width="2740" height="760"/>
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
          <relative_abs_focus_position offsetPos="behind" reference="World::ball" focusPoint.x="2900" focusPoint.y="965"/>
        </goto>
        <next_state name="aim">
          <condition>
            <robot within="50">
              <relative_abs_focus_position offsetPos="behind" reference="World::ball" focusPoint.x="2900" focusPoint.y="965"/>
            </robot>
          </condition>
        </next_state>
      </state>
      <!-- Aim, but not for ever: near a corner no set-up gives a shot, so after 1.5 s the robot
           nudges the ball to change the situation. Off the set-up point: set up again. -->
      <state name="aim" maxExecMicroSecs="1500000">
        <goto within="20">
          <control_command avoidBall="true"/>
          <relative_abs_focus_position offsetPos="behind" reference="World::ball" focusPoint.x="2900" focusPoint.y="965"/>
        </goto>
        <turn direction="towards">
          <reference_position reference="World::ball"/>
        </turn>
        <next_state name="nudge"/>
        <trigger_set>
          <trigger_next_state targetName="goBehind">
            <condition>
              <robot fartherThan="90">
                <relative_abs_focus_position offsetPos="behind" reference="World::ball" focusPoint.x="2900" focusPoint.y="965"/>
              </robot>
            </condition>
          </trigger_next_state>
        </trigger_set>
      </state>
      <state name="nudge" minExecMicroSecs="300000">
        <kick type="forward"/>
        <next_state name="goBehind">
          <condition met="true"/>
        </next_state>
      </state>
    </execute>
  </behaviour>
</behaviours>
