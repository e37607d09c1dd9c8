<?xml version="1.0" encoding="UTF-8"?>
<behaviour name="b">
  <applicability value="1"/>
  <execute initialState="s">
    <state name="s">
      <goto>
        <absolute_position x="1" y="1"/>
      </goto>
      <goto>
        <absolute_position x="2" y="2"/>
      </goto>
      <next_state name="s">
        <condition met="true"/>
      </next_state>
    </state>
  </execute>
</behaviour>
