<?xml version="1.0" encoding="UTF-8"?>
<behaviours>
  <behaviour name="root">
    <behaviour_list>
      <behaviour_ref name="lazy"/>
    </behaviour_list>
    <applicability value="1"/>
    <execute useBehaviourList="true"/>
  </behaviour>
  <behaviour name="lazy">
    <applicability/>
    <execute/>
  </behaviour>
</behaviours>
