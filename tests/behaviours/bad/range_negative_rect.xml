<?xml version="1.0" encoding="UTF-8"?>
<behaviour name="b">
  <applicability>
    <condition>
      <robot>
        <within_rect x="0" y="0" width="-10" height="100"/>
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
