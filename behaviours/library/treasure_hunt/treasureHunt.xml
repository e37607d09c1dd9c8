<?xml version="1.0" encoding="UTF-8"?>
<!DOCTYPE behaviour SYSTEM "../../archangel.dtd">
<!--
  Treasure hunt challenge (thesis 4.1, 4.3.2), Figure 4.13: the root. It fills the target list
  with the treasures, which the vision system reports as obstacles, and lets its two children
  compete: treasureHuntChase drives to the closest unvisited treasure, treasureHuntTurn stays on
  it for five seconds and marks it visited. The list is updatable: a treasure vision missed in the
  first frame (it drops objects now and then) joins the list when it is seen.
-->
<behaviour name="treasureHunt">
  <init>
    <target_list ofType="obstacle" src="World::videoObjects" updatable="true"/>
  </init>
  <behaviour_list>
    <behaviour_ref name="treasureHuntChase"/>
    <behaviour_ref name="treasureHuntTurn"/>
  </behaviour_list>
  <reward value="1"/>
  <applicability value="1"/>
  <execute useBehaviourList="true"/>
</behaviour>
