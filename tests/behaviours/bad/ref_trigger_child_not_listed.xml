<?xml version="1.0" encoding="UTF-8"?>
<behaviours>
  <behaviour name="root">
    <behaviour_list>
      <behaviour_ref name="a"/>
    </behaviour_list>
    <applicability/>
    <execute initialState="s">
      <state name="s">
        <next_state name="s">
          <condition met="true"/>
        </next_state>
        <trigger_set>
          <trigger_child_behaviour targetName="b">
            <condition met="true"/>
          </trigger_child_behaviour>
        </trigger_set>
      </state>
    </execute>
  </behaviour>
  <behaviour name="a">
    <applicability value="0.5"/>
    <execute/>
  </behaviour>
  <behaviour name="b">
    <applicability value="0.5"/>
    <execute/>
  </behaviour>
</behaviours>
