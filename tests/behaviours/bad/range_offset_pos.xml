<?xml version="1.0" encoding="UTF-8"?>
<!-- offsetPos as a distance beyond 100 m, and as neither a name nor a number. -->
<behaviour name="b">
  <applicability value="0.5"/>
  <execute initialState="s">
    <state name="s">
      <goto>
        <relative_ref_focus_position reference="World::ball" offsetPos="250000" focusPoint="World::centerField"/>
      </goto>
      <next_state name="t"><condition met="true"/></next_state>
    </state>
    <state name="t">
      <goto>
        <relative_ref_focus_position reference="World::ball" offsetPos="wayBehind" focusPoint="World::centerField"/>
      </goto>
      <next_state name="s"><condition met="true"/></next_state>
    </state>
  </execute>
</behaviour>
