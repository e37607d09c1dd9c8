<?xml version="1.0" encoding="UTF-8"?>
<behaviours>
  <behaviour name="root">
    <behaviour_list>
      <behaviour_ref name="child"/>
    </behaviour_list>
    <applicability value="1"/>
    <execute/>
  </behaviour>
  <behaviour name="child">
    <applicability value="1"/>
    <execute/>
  </behaviour>
</behaviours>
