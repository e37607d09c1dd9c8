<?xml version="1.0" encoding="UTF-8"?>
<behaviour name="b">
  <applicability value="1"/>
  <execute>
    <goto within="40">
      <absolute_postion x="100" y="100"/>
    </goto>
    <Kick type="forward"/>
  </execute>
</behaviour>
