<?xml version="1.0" encoding="UTF-8"?>
<behaviours>
  <behaviour name="a">
    <behaviour_list>
      <behaviour_ref name="b"/>
    </behaviour_list>
    <applicability/>
    <execute useBehaviourList="true"/>
  </behaviour>
  <behaviour name="b">
    <behaviour_list>
      <behaviour_ref name="a"/>
    </behaviour_list>
    <applicability/>
    <execute useBehaviourList="true"/>
  </behaviour>
</behaviours>
