<?xml version="1.0" encoding="UTF-8"?>
<!-- 'never': a <next_state> to another state without a condition never fires (so its state is a
     dead end and the next one unreachable). 'end': maxExecMicroSecs on an end state (its
     <next_state> names itself) changes nothing. -->
<behaviours>
  <behaviour name="never">
    <applicability value="0.5"/>
    <execute initialState="s">
      <state name="s">
        <goto><absolute_position x="100" y="100"/></goto>
        <next_state name="t"/>
      </state>
      <state name="t">
        <goto><absolute_position x="200" y="200"/></goto>
        <next_state name="t"/>
      </state>
    </execute>
  </behaviour>
  <behaviour name="end">
    <applicability value="0.4"/>
    <execute initialState="s">
      <state name="s">
        <goto><absolute_position x="100" y="100"/></goto>
        <next_state name="t"><condition met="true"/></next_state>
      </state>
      <state name="t" maxExecMicroSecs="500000">
        <goto><absolute_position x="200" y="200"/></goto>
        <next_state name="t"/>
      </state>
    </execute>
  </behaviour>
</behaviours>
