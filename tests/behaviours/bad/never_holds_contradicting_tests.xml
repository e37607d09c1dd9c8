<?xml version="1.0" encoding="UTF-8"?>
<!-- Two tests of one condition that contradict each other: the robot within 100 mm of the ball and
     farther than 300 mm from it; the ball lost and the ball in a rectangle; inside and outside one
     rectangle. Each condition is said once, at its first contradicting pair. -->
<behaviour name="b">
  <applicability>
    <condition>
      <robot within="100"><reference_position reference="World::ball"/><add value="0.2"/></robot>
      <robot fartherThan="300"><reference_position reference="World::ball"/><add value="0.2"/></robot>
    </condition>
    <condition>
      <ball isFound="false"><add value="0.2"/></ball>
      <ball><within_rect x="0" y="0" width="500" height="500"/><add value="0.2"/></ball>
    </condition>
    <condition>
      <robot><within_rect x="0" y="0" width="500" height="500"/><add value="0.2"/></robot>
      <robot><not_within_rect x="0" y="0" width="500" height="500"/><add value="0.2"/></robot>
    </condition>
  </applicability>
  <execute>
    <goto>
      <absolute_position x="100" y="100"/>
    </goto>
  </execute>
</behaviour>
