<?xml version="1.0" encoding="UTF-8"?>
<!-- Goal scoring with a static goalkeeper (thesis 4.1): a robot standing in the middle of the goal
     mouth, a permanent obstacle. The striker runs the variant that aims beside the keeper
     (behaviours/library/goal_scoring_keeper), reusing goBackHome and kickForward. -->
<archangel>
  <include file="goal_scoring.xml"/>
  <behaviours replace="true" path="../../behaviours/library/goal_scoring/goBackHome.xml"/>
  <behaviours path="../../behaviours/library/goal_scoring/kickForward.xml"/>
  <behaviours path="../../behaviours/library/goal_scoring_keeper"/>
  <robot name="striker" root="shootingPastKeeper"/>
  <challenge name="goal_scoring_keeper">
    <static_robot name="keeper" team="yellow" id="0" x="2650" y="760" orientation="180"/>
  </challenge>
</archangel>
