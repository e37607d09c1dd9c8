<?xml version="1.0" encoding="UTF-8"?>
<!DOCTYPE behaviours SYSTEM "../../archangel.dtd">
<!--
  Passing challenge (thesis 4.1, 4.3.5), robot1: the left half (x < 1370); it receives in the upper quadrant (y > 600), dribbles into the lower one and passes along y = 480.
  A robot that receives the ball in its half must dribble it into the other quadrant of its half
  before passing it to the other robot.

  Figures 4.27-4.30 give robot1's goBehindBallForDribble, dribble, goBehindBallForPass and pass
  states; the rest is completed from the text (Figure 4.25, 4.26) and robot2 mirrors robot1
  through the field centre. After the thesis's changes:
    No. 1  dribble drives the ball to an explicit point in the other quadrant;
    No. 2  headHome duplicates robot1PassingGoBackHome, so the drill also works on its own;
    No. 3  the home position is away from the corner;
    No. 4  getting behind the ball avoids the ball, and the dribble set-up point is farBehind;
    No. 5  the dribble destination moved, and going home sets the orientation.
  Dribbling and passing push the ball at a capped speed (maxSpeed), so the ball rolls into the
  other half and stops there instead of running into the far wall, where no robot could get
  behind it.
  The dribble and pass lines keep the ball far enough from the walls that the robot can always
  get behind it (a point "farBehind" a ball near a wall lies outside the field).
-->
<behaviours>
  <behaviour name="robot1Passing">
    <draw_env>
      <pen colour="darkGray"/>
      <line x1="1370" y1="0" x2="1370" y2="1520"/>
      <pen colour="green"/>
      <rect x="0" y="0" width="1370" height="600"/>
    </draw_env>
    <behaviour_list>
      <behaviour_ref name="robot1PassingGoBackHome"/>
      <behaviour_ref name="robot1PassingDrill"/>
    </behaviour_list>
    <reward value="1"/>
    <applicability/>
    <execute useBehaviourList="true"/>
  </behaviour>

  <!-- Applicable when the ball is not found, or not on this robot's half. -->
  <behaviour name="robot1PassingGoBackHome" minExecMicroSecs="300000">
    <draw_env>
      <pen colour="blue"/>
      <rect x="280" y="1180" width="40" height="40"/>
    </draw_env>
    <reward value="1"/>
    <applicability>
      <condition>
        <ball isFound="false">
          <add value="0.8"/>
        </ball>
      </condition>
      <condition>
        <ball isFound="true">
          <not_within_rect x="0" y="0" width="1370" height="1520"/>
          <add value="0.8"/>
        </ball>
      </condition>
    </applicability>
    <execute>
      <goto within="50">
        <control_command avoidBall="true"/>
        <absolute_position x="300" y="1200" orientation="0"/>
      </goto>
    </execute>
  </behaviour>

  <!-- Applicable while the ball is on this robot's half (Figure 4.26). -->
  <behaviour name="robot1PassingDrill">
    <reward value="1"/>
    <applicability>
      <condition>
        <ball isFound="true">
          <within_rect x="0" y="0" width="1370" height="1520"/>
          <add value="0.8"/>
        </ball>
      </condition>
    </applicability>
    <execute initialState="goBehindBallForDribble" autoResetFSM="true">
      <!-- ball is this half of the field (Figure 4.27) -->
      <state name="goBehindBallForDribble">
        <goto>
          <control_command avoidBall="true"/>
          <relative_abs_focus_position offsetPos="farBehind" reference="World::ball" focusPoint.x="600" focusPoint.y="480"/>
        </goto>
        <next_state name="dribble">
          <condition>
            <robot within="50">
              <relative_abs_focus_position offsetPos="farBehind" reference="World::ball" focusPoint.x="600" focusPoint.y="480"/>
            </robot>
          </condition>
        </next_state>
        <!-- trigger if ball reach next quadrant -->
        <trigger_set>
          <trigger_next_state targetName="goBehindBallForPass">
            <condition>
              <ball isFound="true">
                <within_rect x="0" y="0" width="1370" height="600"/>
              </ball>
            </condition>
          </trigger_next_state>
        </trigger_set>
      </state>
      <!-- Figure 4.28: push the ball into the other quadrant. Completed as Passing change No. 1
           suggests ("move towards the ball as well"): from the set-up point behind the ball (on
           its line to the destination) the robot drives straight through the ball, so it keeps
           pushing it however the ball moves; the trigger below sets up again when the robot is no
           longer behind the ball. -->
      <state name="dribble">
        <goto>
          <control_command avoidBall="false" maxSpeed="300"/>
          <relative_ref_focus_position offsetPos="farBehind" reference="World::ball" focusPoint="World::self"/>
        </goto>
        <next_state name="goBehindBallForPass">
          <condition>
            <ball isFound="true">
              <within_rect x="0" y="0" width="1370" height="600"/>
            </ball>
          </condition>
        </next_state>
        <!-- Go back behind ball if we're no longer pushing ball -->
        <trigger_set>
          <trigger_next_state targetName="goBehindBallForDribble">
            <condition>
              <robot>
                <within_rect x="0" y="0" width="1370" height="600"/>
              </robot>
              <!-- AND -->
              <ball>
                <within_rect x="0" y="600" width="1370" height="920"/>
              </ball>
            </condition>
            <!-- OR: the robot is no longer behind the ball (it drove past or beside it) -->
            <condition>
              <robot fartherThan="250">
                <relative_abs_focus_position offsetPos="farBehind" reference="World::ball" focusPoint.x="600" focusPoint.y="480"/>
              </robot>
            </condition>
          </trigger_next_state>
        </trigger_set>
      </state>
      <!-- Figure 4.29: set up behind the ball, aiming at the other half -->
      <state name="goBehindBallForPass">
        <goto>
          <control_command avoidBall="true"/>
          <relative_abs_focus_position offsetPos="behind" reference="World::ball" focusPoint.x="2740" focusPoint.y="560"/>
        </goto>
        <next_state name="pass">
          <condition>
            <robot within="30">
              <relative_abs_focus_position offsetPos="behind" reference="World::ball" focusPoint.x="2740" focusPoint.y="560"/>
            </robot>
          </condition>
        </next_state>
        <!-- trigger if ball crosses the line -->
        <trigger_set>
          <trigger_next_state targetName="headHome">
            <condition>
              <ball isFound="true">
                <within_rect x="1410" y="0" width="1370" height="1520"/>
              </ball>
            </condition>
          </trigger_next_state>
        </trigger_set>
      </state>
      <!-- Figure 4.30: push the ball to the other half. Completed: from the set-up point behind the
           ball on its line to the pass target, the robot drives straight through the ball (a push
           goes where the robot drives), at a capped speed so the ball stops in the other half. -->
      <state name="pass">
        <goto>
          <control_command maxSpeed="550"/>
          <relative_ref_focus_position offsetPos="farBehind" reference="World::ball" focusPoint="World::self"/>
        </goto>
        <next_state name="headHome">
          <condition>
            <ball isFound="true">
              <within_rect x="1410" y="0" width="1370" height="1520"/>
            </ball>
          </condition>
        </next_state>
        <!-- Go back behind ball if we're no longer pushing ball -->
        <trigger_set>
          <trigger_next_state targetName="goBehindBallForPass">
            <condition>
              <robot>
                <within_rect x="1370" y="0" width="1370" height="1520"/>
              </robot>
              <!-- AND -->
              <ball>
                <within_rect x="0" y="0" width="1370" height="1520"/>
              </ball>
            </condition>
            <!-- OR: the ball got away from the robot before crossing -->
            <condition>
              <robot fartherThan="400">
                <relative_abs_focus_position offsetPos="behind" reference="World::ball" focusPoint.x="2740" focusPoint.y="560"/>
              </robot>
            </condition>
          </trigger_next_state>
        </trigger_set>
      </state>
      <!-- Passing change No. 2: go home, and start over when the ball is back on this half -->
      <state name="headHome">
        <goto within="50">
          <control_command avoidBall="true"/>
          <absolute_position x="300" y="1200" orientation="0"/>
        </goto>
        <next_state name="goBehindBallForDribble">
          <condition>
            <ball isFound="true">
              <within_rect x="0" y="0" width="1370" height="1520"/>
            </ball>
          </condition>
        </next_state>
      </state>
    </execute>
  </behaviour>
</behaviours>
