<?xml version="1.0" encoding="UTF-8"?>
<!-- A <goto> with two positions, one with two <control_command>s, and a <control_command> that
     sets nothing. -->
<behaviour name="b">
  <applicability value="0.5"/>
  <execute initialState="s">
    <state name="s">
      <goto>
        <absolute_position x="100" y="100"/>
        <reference_position reference="World::ball"/>
      </goto>
      <next_state name="t"><condition met="true"/></next_state>
    </state>
    <state name="t">
      <goto>
        <absolute_position x="100" y="100"/>
        <control_command avoidBall="true"/>
        <control_command avoidRobots="true"/>
      </goto>
      <next_state name="u"><condition met="true"/></next_state>
    </state>
    <state name="u">
      <goto>
        <absolute_position x="100" y="100"/>
        <control_command/>
      </goto>
      <next_state name="s"><condition met="true"/></next_state>
    </state>
  </execute>
</behaviour>
