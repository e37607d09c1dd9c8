<?xml version="1.0" encoding="UTF-8"?>
<behaviour name="b">
  <applicability value="1"/>
  <execute>
    <goto>
      <absolute_position x="100" y="-inf"/>
    </goto>
  </execute>
</behaviour>
