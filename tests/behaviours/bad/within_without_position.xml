<?xml version="1.0" encoding="UTF-8"?>
<behaviour name="b">
  <applicability>
    <condition>
      <robot within="50">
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
