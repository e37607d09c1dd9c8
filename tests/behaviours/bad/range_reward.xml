<?xml version="1.0" encoding="UTF-8"?>
<behaviour name="b">
  <reward value="-0.25"/>
  <applicability value="1"/>
  <execute>
    <goto>
      <absolute_position x="100" y="100"/>
    </goto>
  </execute>
</behaviour>
