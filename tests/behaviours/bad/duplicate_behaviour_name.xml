<?xml version="1.0" encoding="UTF-8"?>
<behaviours>
  <behaviour name="twin">
    <applicability value="1"/>
    <execute/>
  </behaviour>
  <behaviour name="twin">
    <applicability value="1"/>
    <execute/>
  </behaviour>
</behaviours>
