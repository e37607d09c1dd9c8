<?xml version="1.0" encoding="UTF-8"?>
<behavior name="b">
  <applicability value="1"/>
  <execute/>
</behavior>
