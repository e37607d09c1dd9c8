<?xml version="1.0" encoding="UTF-8"?>
<!-- An element inside one the language keeps empty. -->
<behaviour name="b">
  <applicability value="0.5"/>
  <execute>
    <goto>
      <absolute_position x="100" y="100"><reference_position reference="World::ball"/></absolute_position>
    </goto>
  </execute>
</behaviour>
