<?xml version="1.0" encoding="UTF-8"?>
<behaviour name="b" minExecMicroSecs="1.5">
  <applicability value="1"/>
  <execute>
    <goto>
      <absolute_position x="100" y="100"/>
    </goto>
  </execute>
</behaviour>
