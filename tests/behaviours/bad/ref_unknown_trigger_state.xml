<?xml version="1.0" encoding="UTF-8"?>
<behaviour name="b">
  <applicability value="1"/>
  <execute initialState="a">
    <state name="a">
      <next_state name="a">
        <condition met="true"/>
      </next_state>
      <trigger_set>
        <trigger_next_state targetName="nowhere">
          <condition met="true"/>
        </trigger_next_state>
      </trigger_set>
    </state>
  </execute>
</behaviour>
