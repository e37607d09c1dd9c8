<?xml version="1.0" encoding="UTF-8"?>
<behaviour name="b">
  <applicability value="1"/>
  <execute>
    <kick type="foward"/>
  </execute>
</behaviour>
