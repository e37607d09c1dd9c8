<?xml version="1.0" encoding="UTF-8"?>
<!DOCTYPE behaviours SYSTEM "../../archangel.dtd">
<!--
  Treasure Hunt change No. 2 (thesis 4.3.2): the IR tanks cannot turn on the spot, so on a
  treasure they must not move at all. treasureHuntTurnTank is treasureHuntTurn with its two turn
  actions removed (the thesis's "six lines"); treasureHuntChase is reused unchanged. A tank
  robot's root is treasureHuntTank.
-->
<behaviours>
  <behaviour name="treasureHuntTank">
    <init>
      <target_list ofType="obstacle" src="World::videoObjects" updatable="true"/>
    </init>
    <behaviour_list>
      <behaviour_ref name="treasureHuntChase"/>
      <behaviour_ref name="treasureHuntTurnTank"/>
    </behaviour_list>
    <reward value="1"/>
    <applicability value="1"/>
    <execute useBehaviourList="true"/>
  </behaviour>

  <behaviour name="treasureHuntTurnTank" minExecMicroSecs="5000000">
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
        <next_state name="stateTurn2">
          <condition met="1"/>
        </next_state>
      </state>
    </execute>
  </behaviour>
</behaviours>
