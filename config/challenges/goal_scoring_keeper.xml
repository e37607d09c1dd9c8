<?xml version="1.0" encoding="UTF-8"?>
<!-- Goal scoring with a static goalkeeper (thesis 4.1): a robot standing in the middle of the goal
     mouth, a permanent obstacle. -->
<archangel>
  <include file="goal_scoring.xml"/>
  <challenge name="goal_scoring_keeper">
    <static_robot name="keeper" team="yellow" id="0" x="2650" y="760" orientation="180"/>
  </challenge>
</archangel>
