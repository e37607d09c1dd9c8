<?xml version="1.0" encoding="UTF-8"?>
<!-- A behaviour list that names one behaviour twice, and one that names its own behaviour. -->
<behaviours>
  <behaviour name="root">
    <behaviour_list>
      <behaviour_ref name="a"/>
      <behaviour_ref name="a"/>
    </behaviour_list>
    <applicability value="0.5"/>
    <execute useBehaviourList="true"/>
  </behaviour>
  <behaviour name="a">
    <behaviour_list>
      <behaviour_ref name="a"/>
    </behaviour_list>
    <applicability value="0.5"/>
    <execute useBehaviourList="true"/>
  </behaviour>
</behaviours>
