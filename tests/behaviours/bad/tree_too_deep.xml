<?xml version="1.0" encoding="UTF-8"?>
<!-- 17 levels of behaviour lists: the engine descends 16 in one cycle. -->
<behaviours>
  <behaviour name="level0"><behaviour_list><behaviour_ref name="level1"/></behaviour_list>
    <applicability value="1"/><execute useBehaviourList="true"/></behaviour>
  <behaviour name="level1"><behaviour_list><behaviour_ref name="level2"/></behaviour_list>
    <applicability value="1"/><execute useBehaviourList="true"/></behaviour>
  <behaviour name="level2"><behaviour_list><behaviour_ref name="level3"/></behaviour_list>
    <applicability value="1"/><execute useBehaviourList="true"/></behaviour>
  <behaviour name="level3"><behaviour_list><behaviour_ref name="level4"/></behaviour_list>
    <applicability value="1"/><execute useBehaviourList="true"/></behaviour>
  <behaviour name="level4"><behaviour_list><behaviour_ref name="level5"/></behaviour_list>
    <applicability value="1"/><execute useBehaviourList="true"/></behaviour>
  <behaviour name="level5"><behaviour_list><behaviour_ref name="level6"/></behaviour_list>
    <applicability value="1"/><execute useBehaviourList="true"/></behaviour>
  <behaviour name="level6"><behaviour_list><behaviour_ref name="level7"/></behaviour_list>
    <applicability value="1"/><execute useBehaviourList="true"/></behaviour>
  <behaviour name="level7"><behaviour_list><behaviour_ref name="level8"/></behaviour_list>
    <applicability value="1"/><execute useBehaviourList="true"/></behaviour>
  <behaviour name="level8"><behaviour_list><behaviour_ref name="level9"/></behaviour_list>
    <applicability value="1"/><execute useBehaviourList="true"/></behaviour>
  <behaviour name="level9"><behaviour_list><behaviour_ref name="level10"/></behaviour_list>
    <applicability value="1"/><execute useBehaviourList="true"/></behaviour>
  <behaviour name="level10"><behaviour_list><behaviour_ref name="level11"/></behaviour_list>
    <applicability value="1"/><execute useBehaviourList="true"/></behaviour>
  <behaviour name="level11"><behaviour_list><behaviour_ref name="level12"/></behaviour_list>
    <applicability value="1"/><execute useBehaviourList="true"/></behaviour>
  <behaviour name="level12"><behaviour_list><behaviour_ref name="level13"/></behaviour_list>
    <applicability value="1"/><execute useBehaviourList="true"/></behaviour>
  <behaviour name="level13"><behaviour_list><behaviour_ref name="level14"/></behaviour_list>
    <applicability value="1"/><execute useBehaviourList="true"/></behaviour>
  <behaviour name="level14"><behaviour_list><behaviour_ref name="level15"/></behaviour_list>
    <applicability value="1"/><execute useBehaviourList="true"/></behaviour>
  <behaviour name="level15"><behaviour_list><behaviour_ref name="level16"/></behaviour_list>
    <applicability value="1"/><execute useBehaviourList="true"/></behaviour>
  <behaviour name="level16"><applicability value="1"/><execute/></behaviour>
</behaviours>
