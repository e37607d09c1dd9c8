<?xml version="1.0" encoding="UTF-8"?>
<!-- A ball that is not found is nowhere: isFound="false" with a rectangle can never hold. -->
<behaviour name="b">
  <applicability>
    <condition>
      <ball isFound="false">
        <within_rect x="0" y="0" width="500" height="500"/>
        <add value="0.5"/>
      </ball>
    </condition>
  </applicability>
  <execute>
    <goto>
      <absolute_position x="100" y="100"/>
    </goto>
  </execute>
</behaviour>
