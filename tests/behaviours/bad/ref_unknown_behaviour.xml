<?xml version="1.0" encoding="UTF-8"?>
<behaviours>
  <behaviour name="root">
    <behaviour_list>
      <behaviour_ref name="chaseBal"/>
    </behaviour_list>
    <applicability/>
    <execute useBehaviourList="true"/>
  </behaviour>
  <behaviour name="chaseBall">
    <applicability value="1"/>
    <execute>
      <goto>
        <reference_position reference="World::ball"/>
      </goto>
    </execute>
  </behaviour>
</behaviours>
