<?xml version="1.0" encoding="UTF-8"?>
<!-- <shot_on_goal> without either facing attribute, and with a facing that is not a boolean. -->
<behaviour name="b">
  <applicability>
    <condition>
      <shot_on_goal probability="high"><add value="0.5"/></shot_on_goal>
    </condition>
    <condition>
      <shot_on_goal facingGoal="sometimes" probability="high"><add value="0.5"/></shot_on_goal>
    </condition>
  </applicability>
  <execute>
    <goto>
      <absolute_position x="100" y="100"/>
    </goto>
  </execute>
</behaviour>
