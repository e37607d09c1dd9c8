<?xml version="1.0" encoding="UTF-8"?>
<behaviour name="b">
  <applicability value="1"/>
  <execute initialState="start">
    <state name="begin">
      <next_state name="begin">
        <condition met="true"/>
      </next_state>
    </state>
  </execute>
</behaviour>
