<?xml version="1.0" encoding="UTF-8"?>
<behaviour name="b">
  <reward value="1"/>
  <applicability value="1"/>
</behaviour>
