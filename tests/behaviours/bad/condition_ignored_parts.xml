<?xml version="1.0" encoding="UTF-8"?>
<!-- In a transition: met="true" with tests inside (the tests decide nothing), and an <add> (it only
     counts in <applicability>). -->
<behaviour name="b">
  <applicability value="0.5"/>
  <execute initialState="s">
    <state name="s">
      <goto>
        <absolute_position x="100" y="100"/>
      </goto>
      <next_state name="t">
        <condition met="true">
          <ball isFound="true"/>
        </condition>
      </next_state>
    </state>
    <state name="t">
      <turn direction="towards">
        <reference_position reference="World::ball"/>
      </turn>
      <next_state name="s">
        <condition>
          <ball isFound="true"><add value="0.3"/></ball>
        </condition>
      </next_state>
    </state>
  </execute>
</behaviour>
