<?xml version="1.0" encoding="UTF-8"?>
<!DOCTYPE behaviour [
  <!ENTITY secret SYSTEM "file:///etc/passwd">
]>
<behaviour name="b">&secret;</behaviour>
