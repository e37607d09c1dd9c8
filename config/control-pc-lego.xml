<?xml version="1.0" encoding="UTF-8"?>
<!--
  The thesis's lab: Lego robots seen by an overhead camera running ssl-vision (multicast, port
  10006) and driven by infrared. One LIRC transmitter (/dev/lirc0) sends LEGO Power Functions
  Combo PWM to each robot's receivers (a holonomic robot has two: its channel and the next).
  Robots on one transmitter share a sender thread (sender="ir"), so their signals never overlap.
  A Mindstorms RCX robot would take <link type="rcx" device="/dev/ttyUSB0" interval_ms="400"/>
  (its IR tower at 2400 baud carries about 220 bytes a second).

  A device that is missing is reported at start and retried every second; the other robots run.
-->
<archangel>
  <include file="defaults.xml"/>
  <behaviours path="../behaviours/library/passing"/>
  <vision source="udp" address="224.5.23.2" port="10006" scale="1" flip="false"/>
  <shm roudi="external" app_name="archangel"/>
  <control period_us="10000" vision_timeout_ms="200" priority="80" sender_priority="70" cpu="1" sender_cpu="1"/>
  <robot name="passer" team="blue" id="0" kind="lego" root="robot1Passing">
    <!-- the robots wander after 3 s without IR (thesis 4.3.3): keep-alives well inside that. Each
         robot takes two Combo PWM messages (two receivers), up to 27.5 ms of IR: 60 ms covers both. -->
    <link type="power_functions" device="/dev/lirc0" channel="0" interval_ms="60" keep_alive_ms="300"
          stop_after_ms="1000" sender="ir"/>
  </robot>
  <robot name="receiver" team="blue" id="1" kind="lego" root="robot2Passing">
    <link type="power_functions" device="/dev/lirc0" channel="2" interval_ms="60" keep_alive_ms="300"
          stop_after_ms="1000" sender="ir"/>
  </robot>
</archangel>
