<?xml version="1.0" encoding="UTF-8"?>
<behaviour name="b">
  <applicability value="1"/>
  <execute initialState="a">
    <state name="a">
      <next_state name="b">
        <condition/>
      </next_state>
    </state>
    <state name="b">
      <next_state name="a">
        <condition met="true"/>
      </next_state>
    </state>
  </execute>
</behaviour>
