<?xml version="1.0" encoding="UTF-8"?>
<!DOCTYPE behaviour SYSTEM "../../archangel.dtd">
<!--
  KickForward, Figure 4.24 (thesis 4.3.4). Runs at least 0.15 s. Applicable when the robot is
  close to the ball (Goal Scoring change No. 4: "within two hundred millimeters of the ball"; the
  figure shows 180, the text 200, used here so a robot on its set-up point 160 mm behind the ball
  is always close enough) and lined up with it and the goal with a high probability of a goal.
  Goal Scoring change No. 5: after the kick, back up when the ball is in the goal or lost from
  sight (the robot may be hiding it), then try again; each state lasts at least 70 ms.
-->
<behaviour name="kickForward" minExecMicroSecs="150000">
  <init/>
  <reward value="1"/>
  <applicability>
    <condition>
      <robot within="200">
        <reference_position reference="World::ball"/>
        <add value="0.2"/>
      </robot>
      <shot_on_goal checkFacingGoal="true" probability="high">
        <add value="0.25"/>
      </shot_on_goal>
    </condition>
  </applicability>
  <execute initialState="kick" autoResetFSM="true">
    <state name="kick" minExecMicroSecs="70000">
      <kick type="forward"/>
      <next_state name="backup">
        <condition>
          <ball isFound="false"/>
        </condition>
      </next_state>
      <trigger_set>
        <trigger_next_state targetName="backup">
          <condition>
            <ball>
              <within_rect x="2741" y="435" width="200" height="650"/>
            </ball>
          </condition>
        </trigger_next_state>
      </trigger_set>
    </state>
    <state name="backup" minExecMicroSecs="70000">
      <kick type="reverse"/>
      <next_state name="kick">
        <condition met="1"/>
      </next_state>
    </state>
  </execute>
</behaviour>
