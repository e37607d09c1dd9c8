<!-- Every element and attribute of the behaviour language in one file (facingGoal: the other
     spelling of checkFacingGoal): tests/behaviours/language_test.cpp gives the parser an unknown
     attribute on each element in turn, and validate_library.sh holds it to the DTD and the XSD. -->
<behaviours xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
            xsi:noNamespaceSchemaLocation="../../behaviours/archangel.xsd">
<behaviour name="a" minExecMicroSecs="0">
  <init><target_list src="World::videoObjects" ofType="obstacle" updatable="true" sortBy="unsorted"/></init>
  <draw_env><pen colour="red"/><line x1="0" y1="0" x2="1" y2="1"/><rect x="0" y="0" width="1" height="1"/></draw_env>
  <behaviour_list><behaviour_ref name="b"/></behaviour_list>
  <reward value="0.5"/>
  <applicability value="0.1">
    <condition met="true"><robot within="100"><reference_position reference="World::ball"/>
      <within_rect x="0" y="0" width="10" height="10"/><add value="0.1"/></robot></condition>
    <condition><ball isFound="true" fartherThan="5"><absolute_position x="1" y="2" orientation="0"/>
      <not_within_rect x="0" y="0" width="1" height="1"/><subtract value="0.1"/></ball></condition>
    <condition><shot_on_goal checkFacingGoal="true" probability="high"/></condition>
  </applicability>
  <execute initialState="s" autoResetFSM="false" useBehaviourList="true">
    <state name="s" minExecMicroSecs="0" maxExecMicroSecs="1000">
      <goto within="10"><control_command avoidBall="true" avoidObstacles="true" avoidRobots="false"
          maxSpeed="100"/>
        <relative_ref_focus_position reference="World::ball" offsetPos="behind" focusPoint="World::theirGoalCenter"/></goto>
      <turn direction="towards">
        <relative_abs_focus_position reference="World::ball" offsetPos="behind" focusPoint.x="1" focusPoint.y="2"/></turn>
      <kick type="forward"/>
      <mark_complete target="closestTarget"/>
      <next_state name="s"><condition/></next_state>
      <trigger_set><trigger_next_state targetName="s"><condition/></trigger_next_state>
        <trigger_child_behaviour targetName="b"><condition/></trigger_child_behaviour></trigger_set>
    </state>
  </execute>
</behaviour>
<behaviour name="b"><applicability/><execute/></behaviour>
</behaviours>
