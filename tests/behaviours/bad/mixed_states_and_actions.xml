<?xml version="1.0" encoding="UTF-8"?>
<behaviour name="b">
  <applicability value="1"/>
  <execute initialState="s">
    <kick type="forward"/>
    <state name="s">
      <next_state name="s">
        <condition met="true"/>
      </next_state>
    </state>
  </execute>
</behaviour>
