<?xml version="1.0" encoding="UTF-8"?>
<!--
  A control PC driving SSL-style robots in grSim (or behind grSim's protocol): vision from grSim's
  multicast group on port 10020, commands as grSim_Packet to port 20011. For ssl-vision use port
  10006; for a simulator that takes only the SSL simulation protocol (the ER-Force simulator),
  <link type="ssl_sim" address="..."/> sends RobotControl to its port 10301 (blue) or 10302
  (yellow); for a real robot team change each <link> (serial bridge, Power Functions IR over LIRC,
  RCX tower; see config/control-pc-lego.xml and docs/deployment.md).

  grSim's field is 12 x 9 m (division A) with the origin at its centre: the transform maps it to
  the behaviour frame's corner origin, scaled onto the thesis field the behaviours were written
  for (scale 0: fitted from the geometry packets).
-->
<archangel>
  <include file="defaults.xml"/>
  <behaviours path="../behaviours/library/goal_scoring"/>
  <!-- With a second field's vision on the same group and port, add sender="ADDRESS" (this field's vision PC);
       without it the first sender heard is taken and any other is dropped with a warning. -->
  <vision source="udp" address="224.5.23.2" port="10020" interface="0.0.0.0" scale="0" flip="false"/>
  <!-- deployment: RouDi runs as a service (iox-roudi); the daemon connects to it -->
  <shm roudi="external" app_name="archangel"/>
  <control period_us="10000" vision_timeout_ms="200" priority="80" sender_priority="70" cpu="-1" sender_cpu="-1"/>
  <robot name="striker" team="blue" id="0" kind="ssl" root="shooting">
    <link type="grsim" address="127.0.0.1" port="20011" interval_ms="16" keep_alive_ms="100" stop_after_ms="500"
          sender="grsim"/>
  </robot>
</archangel>
