<?xml version="1.0" encoding="UTF-8"?>
<!--
  Run it with: archangel sim --challenge goal_scoring --behaviours DIR
-->
<behaviour name="b">
  <applicability value="1"/>
</behaviour>
