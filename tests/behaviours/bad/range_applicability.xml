<?xml version="1.0" encoding="UTF-8"?>
<behaviour name="b">
  <applicability value="1.5"/>
  <execute>
    <goto>
      <absolute_position x="100" y="100"/>
    </goto>
  </execute>
</behaviour>
