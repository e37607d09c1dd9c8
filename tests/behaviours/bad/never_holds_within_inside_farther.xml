<?xml version="1.0" encoding="UTF-8"?>
<!-- A robot test can never hold when it must be within 100 mm of a point and farther than 200 mm from it. -->
<behaviour name="b">
  <applicability>
    <condition>
      <robot within="100" fartherThan="200">
        <reference_position reference="World::ball"/>
        <add value="0.5"/>
      </robot>
    </condition>
  </applicability>
  <execute>
    <goto>
      <absolute_position x="100" y="100"/>
    </goto>
  </execute>
</behaviour>
