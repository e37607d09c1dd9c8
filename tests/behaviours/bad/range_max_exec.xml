<?xml version="1.0" encoding="UTF-8"?>
<!-- maxExecMicroSecs of 0, and below the state's minExecMicroSecs. -->
<behaviour name="b">
  <applicability value="0.5"/>
  <execute initialState="s">
    <state name="s" maxExecMicroSecs="0">
      <goto><absolute_position x="100" y="100"/></goto>
      <next_state name="t"><condition met="true"/></next_state>
    </state>
    <state name="t" minExecMicroSecs="2000000" maxExecMicroSecs="1000000">
      <goto><absolute_position x="200" y="200"/></goto>
      <next_state name="s"/>
    </state>
  </execute>
</behaviour>
