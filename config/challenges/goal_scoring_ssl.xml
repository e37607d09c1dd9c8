<?xml version="1.0" encoding="UTF-8"?>
<!-- Goal scoring with the robot config/control-pc.xml drives in grSim: the SSL-style kind with a
     kicker (config/defaults.xml, "ssl"), on the thesis's field. The shipped set kicks from a state
     that drives nowhere, as the Lego robots kicked by driving; a kicker fires only with the ball at
     it, so the kicker kind's command generator drives it ahead onto the ball. The check before a set
     goes to grSim: `archangel sim` of this challenge over 20 seeds (docs/authoring.md). -->
<archangel>
  <include file="goal_scoring.xml"/>
  <robot name="striker" kind="ssl"/>
</archangel>
