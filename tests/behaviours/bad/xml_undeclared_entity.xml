<?xml version="1.0" encoding="UTF-8"?>
<!DOCTYPE behaviour SYSTEM "http://example.invalid/evil.dtd">
<behaviour name="b">
  <applicability value="1"/>
  <execute>&payload;</execute>
</behaviour>
