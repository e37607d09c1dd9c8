<?xml version="1.0" encoding="UTF-8"?>
<!DOCTYPE behaviour SYSTEM "../../archangel.dtd">
<!--
  Goal scoring challenge (thesis 4.1, 4.3.4), the root: kick the ball into the empty net (or past
  a static goalkeeper) as often as possible. Final form after Goal Scoring change No. 3 (Figure
  4.23): LineUpToKick was merged into MoveBehindBall as its Aim state.
  Its applicability is empty, so it is that of its best child (thesis 3.2.5).
-->
<behaviour name="shooting">
  <behaviour_list>
    <behaviour_ref name="goBackHome"/>
    <behaviour_ref name="moveBehindBallAndAim"/>
    <behaviour_ref name="kickForward"/>
  </behaviour_list>
  <reward value="1"/>
  <applicability/>
  <execute useBehaviourList="true"/>
</behaviour>
