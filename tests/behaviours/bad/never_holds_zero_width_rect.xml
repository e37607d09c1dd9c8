<?xml version="1.0" encoding="UTF-8"?>
<!-- A robot inside a rectangle of zero width can never be. -->
<behaviour name="b">
  <applicability>
    <condition>
      <robot>
        <within_rect x="0" y="0" width="0" height="500"/>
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
