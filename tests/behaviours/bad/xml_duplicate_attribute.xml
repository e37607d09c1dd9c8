<?xml version="1.0" encoding="UTF-8"?>
<behaviour name="b" name="c">
  <applicability value="1"/>
  <execute/>
</behaviour>
