<?xml version="1.0" encoding="UTF-8"?>
<behaviours>
  <behaviour name="root">
    <behaviour_list>
      <behaviour_ref name="eat"/>
      <behaviour_ref name="drink"/>
    </behaviour_list>
    <applicability/>
    <execute useBehaviourList="true"/>
  </behaviour>
  <behaviour name="eat">
    <reward value="0.5"/>
    <applicability>
      <condition>
        <robot fartherThan="100">
          <absolute_position x="300" y="300"/>
          <add value="0.6"/>
        </robot>
      </condition>
    </applicability>
    <execute>
      <goto>
        <absolute_position x="300" y="300"/>
      </goto>
    </execute>
  </behaviour>
  <behaviour name="drink">
    <reward value="0.5"/>
    <applicability>
      <condition>
        <robot fartherThan="100">
          <absolute_position x="2400" y="1200"/>
          <add value="0.6"/>
        </robot>
      </condition>
    </applicability>
    <execute>
      <goto>
        <absolute_position x="2400" y="1200"/>
      </goto>
    </execute>
  </behaviour>
</behaviours>
