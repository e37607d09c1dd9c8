<?xml version="1.0" encoding="UTF-8"?>
<behaviour name="b">
  <applicability>
    <condition>
      <shot_on_goal checkFacingGoal="true" probability="certain">
        <add value="0.5"/>
      </shot_on_goal>
    </condition>
  </applicability>
  <execute>
    <goto>
      <absolute_position x="100" y="100"/>
    </goto>
  </execute>
</behaviour>
