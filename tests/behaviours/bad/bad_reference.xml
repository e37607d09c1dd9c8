<?xml version="1.0" encoding="UTF-8"?>
<behaviour name="b">
  <applicability value="1"/>
  <execute>
    <goto>
      <reference_position reference="World::moon"/>
    </goto>
  </execute>
</behaviour>
