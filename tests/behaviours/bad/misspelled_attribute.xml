<?xml version="1.0" encoding="UTF-8"?>
<behaviour name="b">
  <applicability>
    <condition>
      <ball isfound="true">
        <add value="0.5"/>
      </ball>
    </condition>
  </applicability>
  <execute>
    <kick type="forward"/>
  </execute>
</behaviour>
