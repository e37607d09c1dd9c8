<?xml version="1.0" encoding="UTF-8"?>
<behaviour name="b">
  <applicability>
    <condition>
      <ball isFound="true">
        <add value="2"/>
      </ball>
    </condition>
  </applicability>
  <execute>
    <goto>
      <absolute_position x="100" y="100"/>
    </goto>
  </execute>
</behaviour>
