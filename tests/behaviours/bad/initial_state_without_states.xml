<?xml version="1.0" encoding="UTF-8"?>
<!-- initialState names a state of an <execute> that has only direct actions. -->
<behaviour name="b">
  <applicability value="0.5"/>
  <execute initialState="s">
    <goto>
      <absolute_position x="100" y="100"/>
    </goto>
  </execute>
</behaviour>
