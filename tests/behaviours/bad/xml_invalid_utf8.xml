<?xml version="1.0" encoding="UTF-8"?>
<behaviour name="cafÃ(">
  <applicability value="1"/>
  <execute/>
</behaviour>
