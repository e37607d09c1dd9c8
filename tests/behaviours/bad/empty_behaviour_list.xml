<?xml version="1.0" encoding="UTF-8"?>
<!-- A <behaviour_list> with nothing in it. -->
<behaviour name="b">
  <behaviour_list/>
  <applicability value="0.5"/>
  <execute>
    <goto>
      <absolute_position x="100" y="100"/>
    </goto>
  </execute>
</behaviour>
