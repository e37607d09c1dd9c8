<?xml version="1.0" encoding="UTF-8"?>
<!--
  The daemon's embedded default (`archangel run` without -config): the goal-scoring scenario, with
  the field simulator as the world inside the daemon. Its frames reach the control thread through
  shared memory (an iceoryx RouDi in this process), exactly as a camera's would; the robot's
  commands leave through its sender thread. `archangel status` reads the statistics meanwhile.
-->
<archangel>
  <include file="challenges/goal_scoring.xml"/>
  <vision source="sim"/>
  <shm roudi="in_process" app_name="archangel"/>
  <control priority="80" sender_priority="70"/>
</archangel>
