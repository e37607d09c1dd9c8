<?xml version="1.0" encoding="UTF-8"?>
<!-- 65 behaviours with a target list each: a table holds 64. Every rule holds; flattening refuses. -->
<behaviours>
  <behaviour name="chase0"><init><target_list src="World::videoObjects"/></init><applicability value="1"/>
    <execute><goto><reference_position reference="closestTarget"/></goto></execute></behaviour>
  <behaviour name="chase1"><init><target_list src="World::videoObjects"/></init><applicability value="1"/>
    <execute><goto><reference_position reference="closestTarget"/></goto></execute></behaviour>
  <behaviour name="chase2"><init><target_list src="World::videoObjects"/></init><applicability value="1"/>
    <execute><goto><reference_position reference="closestTarget"/></goto></execute></behaviour>
  <behaviour name="chase3"><init><target_list src="World::videoObjects"/></init><applicability value="1"/>
    <execute><goto><reference_position reference="closestTarget"/></goto></execute></behaviour>
  <behaviour name="chase4"><init><target_list src="World::videoObjects"/></init><applicability value="1"/>
    <execute><goto><reference_position reference="closestTarget"/></goto></execute></behaviour>
  <behaviour name="chase5"><init><target_list src="World::videoObjects"/></init><applicability value="1"/>
    <execute><goto><reference_position reference="closestTarget"/></goto></execute></behaviour>
  <behaviour name="chase6"><init><target_list src="World::videoObjects"/></init><applicability value="1"/>
    <execute><goto><reference_position reference="closestTarget"/></goto></execute></behaviour>
  <behaviour name="chase7"><init><target_list src="World::videoObjects"/></init><applicability value="1"/>
    <execute><goto><reference_position reference="closestTarget"/></goto></execute></behaviour>
  <behaviour name="chase8"><init><target_list src="World::videoObjects"/></init><applicability value="1"/>
    <execute><goto><reference_position reference="closestTarget"/></goto></execute></behaviour>
  <behaviour name="chase9"><init><target_list src="World::videoObjects"/></init><applicability value="1"/>
    <execute><goto><reference_position reference="closestTarget"/></goto></execute></behaviour>
  <behaviour name="chase10"><init><target_list src="World::videoObjects"/></init><applicability value="1"/>
    <execute><goto><reference_position reference="closestTarget"/></goto></execute></behaviour>
  <behaviour name="chase11"><init><target_list src="World::videoObjects"/></init><applicability value="1"/>
    <execute><goto><reference_position reference="closestTarget"/></goto></execute></behaviour>
  <behaviour name="chase12"><init><target_list src="World::videoObjects"/></init><applicability value="1"/>
    <execute><goto><reference_position reference="closestTarget"/></goto></execute></behaviour>
  <behaviour name="chase13"><init><target_list src="World::videoObjects"/></init><applicability value="1"/>
    <execute><goto><reference_position reference="closestTarget"/></goto></execute></behaviour>
  <behaviour name="chase14"><init><target_list src="World::videoObjects"/></init><applicability value="1"/>
    <execute><goto><reference_position reference="closestTarget"/></goto></execute></behaviour>
  <behaviour name="chase15"><init><target_list src="World::videoObjects"/></init><applicability value="1"/>
    <execute><goto><reference_position reference="closestTarget"/></goto></execute></behaviour>
  <behaviour name="chase16"><init><target_list src="World::videoObjects"/></init><applicability value="1"/>
    <execute><goto><reference_position reference="closestTarget"/></goto></execute></behaviour>
  <behaviour name="chase17"><init><target_list src="World::videoObjects"/></init><applicability value="1"/>
    <execute><goto><reference_position reference="closestTarget"/></goto></execute></behaviour>
  <behaviour name="chase18"><init><target_list src="World::videoObjects"/></init><applicability value="1"/>
    <execute><goto><reference_position reference="closestTarget"/></goto></execute></behaviour>
  <behaviour name="chase19"><init><target_list src="World::videoObjects"/></init><applicability value="1"/>
    <execute><goto><reference_position reference="closestTarget"/></goto></execute></behaviour>
  <behaviour name="chase20"><init><target_list src="World::videoObjects"/></init><applicability value="1"/>
    <execute><goto><reference_position reference="closestTarget"/></goto></execute></behaviour>
  <behaviour name="chase21"><init><target_list src="World::videoObjects"/></init><applicability value="1"/>
    <execute><goto><reference_position reference="closestTarget"/></goto></execute></behaviour>
  <behaviour name="chase22"><init><target_list src="World::videoObjects"/></init><applicability value="1"/>
    <execute><goto><reference_position reference="closestTarget"/></goto></execute></behaviour>
  <behaviour name="chase23"><init><target_list src="World::videoObjects"/></init><applicability value="1"/>
    <execute><goto><reference_position reference="closestTarget"/></goto></execute></behaviour>
  <behaviour name="chase24"><init><target_list src="World::videoObjects"/></init><applicability value="1"/>
    <execute><goto><reference_position reference="closestTarget"/></goto></execute></behaviour>
  <behaviour name="chase25"><init><target_list src="World::videoObjects"/></init><applicability value="1"/>
    <execute><goto><reference_position reference="closestTarget"/></goto></execute></behaviour>
  <behaviour name="chase26"><init><target_list src="World::videoObjects"/></init><applicability value="1"/>
    <execute><goto><reference_position reference="closestTarget"/></goto></execute></behaviour>
  <behaviour name="chase27"><init><target_list src="World::videoObjects"/></init><applicability value="1"/>
    <execute><goto><reference_position reference="closestTarget"/></goto></execute></behaviour>
  <behaviour name="chase28"><init><target_list src="World::videoObjects"/></init><applicability value="1"/>
    <execute><goto><reference_position reference="closestTarget"/></goto></execute></behaviour>
  <behaviour name="chase29"><init><target_list src="World::videoObjects"/></init><applicability value="1"/>
    <execute><goto><reference_position reference="closestTarget"/></goto></execute></behaviour>
  <behaviour name="chase30"><init><target_list src="World::videoObjects"/></init><applicability value="1"/>
    <execute><goto><reference_position reference="closestTarget"/></goto></execute></behaviour>
  <behaviour name="chase31"><init><target_list src="World::videoObjects"/></init><applicability value="1"/>
    <execute><goto><reference_position reference="closestTarget"/></goto></execute></behaviour>
  <behaviour name="chase32"><init><target_list src="World::videoObjects"/></init><applicability value="1"/>
    <execute><goto><reference_position reference="closestTarget"/></goto></execute></behaviour>
  <behaviour name="chase33"><init><target_list src="World::videoObjects"/></init><applicability value="1"/>
    <execute><goto><reference_position reference="closestTarget"/></goto></execute></behaviour>
  <behaviour name="chase34"><init><target_list src="World::videoObjects"/></init><applicability value="1"/>
    <execute><goto><reference_position reference="closestTarget"/></goto></execute></behaviour>
  <behaviour name="chase35"><init><target_list src="World::videoObjects"/></init><applicability value="1"/>
    <execute><goto><reference_position reference="closestTarget"/></goto></execute></behaviour>
  <behaviour name="chase36"><init><target_list src="World::videoObjects"/></init><applicability value="1"/>
    <execute><goto><reference_position reference="closestTarget"/></goto></execute></behaviour>
  <behaviour name="chase37"><init><target_list src="World::videoObjects"/></init><applicability value="1"/>
    <execute><goto><reference_position reference="closestTarget"/></goto></execute></behaviour>
  <behaviour name="chase38"><init><target_list src="World::videoObjects"/></init><applicability value="1"/>
    <execute><goto><reference_position reference="closestTarget"/></goto></execute></behaviour>
  <behaviour name="chase39"><init><target_list src="World::videoObjects"/></init><applicability value="1"/>
    <execute><goto><reference_position reference="closestTarget"/></goto></execute></behaviour>
  <behaviour name="chase40"><init><target_list src="World::videoObjects"/></init><applicability value="1"/>
    <execute><goto><reference_position reference="closestTarget"/></goto></execute></behaviour>
  <behaviour name="chase41"><init><target_list src="World::videoObjects"/></init><applicability value="1"/>
    <execute><goto><reference_position reference="closestTarget"/></goto></execute></behaviour>
  <behaviour name="chase42"><init><target_list src="World::videoObjects"/></init><applicability value="1"/>
    <execute><goto><reference_position reference="closestTarget"/></goto></execute></behaviour>
  <behaviour name="chase43"><init><target_list src="World::videoObjects"/></init><applicability value="1"/>
    <execute><goto><reference_position reference="closestTarget"/></goto></execute></behaviour>
  <behaviour name="chase44"><init><target_list src="World::videoObjects"/></init><applicability value="1"/>
    <execute><goto><reference_position reference="closestTarget"/></goto></execute></behaviour>
  <behaviour name="chase45"><init><target_list src="World::videoObjects"/></init><applicability value="1"/>
    <execute><goto><reference_position reference="closestTarget"/></goto></execute></behaviour>
  <behaviour name="chase46"><init><target_list src="World::videoObjects"/></init><applicability value="1"/>
    <execute><goto><reference_position reference="closestTarget"/></goto></execute></behaviour>
  <behaviour name="chase47"><init><target_list src="World::videoObjects"/></init><applicability value="1"/>
    <execute><goto><reference_position reference="closestTarget"/></goto></execute></behaviour>
  <behaviour name="chase48"><init><target_list src="World::videoObjects"/></init><applicability value="1"/>
    <execute><goto><reference_position reference="closestTarget"/></goto></execute></behaviour>
  <behaviour name="chase49"><init><target_list src="World::videoObjects"/></init><applicability value="1"/>
    <execute><goto><reference_position reference="closestTarget"/></goto></execute></behaviour>
  <behaviour name="chase50"><init><target_list src="World::videoObjects"/></init><applicability value="1"/>
    <execute><goto><reference_position reference="closestTarget"/></goto></execute></behaviour>
  <behaviour name="chase51"><init><target_list src="World::videoObjects"/></init><applicability value="1"/>
    <execute><goto><reference_position reference="closestTarget"/></goto></execute></behaviour>
  <behaviour name="chase52"><init><target_list src="World::videoObjects"/></init><applicability value="1"/>
    <execute><goto><reference_position reference="closestTarget"/></goto></execute></behaviour>
  <behaviour name="chase53"><init><target_list src="World::videoObjects"/></init><applicability value="1"/>
    <execute><goto><reference_position reference="closestTarget"/></goto></execute></behaviour>
  <behaviour name="chase54"><init><target_list src="World::videoObjects"/></init><applicability value="1"/>
    <execute><goto><reference_position reference="closestTarget"/></goto></execute></behaviour>
  <behaviour name="chase55"><init><target_list src="World::videoObjects"/></init><applicability value="1"/>
    <execute><goto><reference_position reference="closestTarget"/></goto></execute></behaviour>
  <behaviour name="chase56"><init><target_list src="World::videoObjects"/></init><applicability value="1"/>
    <execute><goto><reference_position reference="closestTarget"/></goto></execute></behaviour>
  <behaviour name="chase57"><init><target_list src="World::videoObjects"/></init><applicability value="1"/>
    <execute><goto><reference_position reference="closestTarget"/></goto></execute></behaviour>
  <behaviour name="chase58"><init><target_list src="World::videoObjects"/></init><applicability value="1"/>
    <execute><goto><reference_position reference="closestTarget"/></goto></execute></behaviour>
  <behaviour name="chase59"><init><target_list src="World::videoObjects"/></init><applicability value="1"/>
    <execute><goto><reference_position reference="closestTarget"/></goto></execute></behaviour>
  <behaviour name="chase60"><init><target_list src="World::videoObjects"/></init><applicability value="1"/>
    <execute><goto><reference_position reference="closestTarget"/></goto></execute></behaviour>
  <behaviour name="chase61"><init><target_list src="World::videoObjects"/></init><applicability value="1"/>
    <execute><goto><reference_position reference="closestTarget"/></goto></execute></behaviour>
  <behaviour name="chase62"><init><target_list src="World::videoObjects"/></init><applicability value="1"/>
    <execute><goto><reference_position reference="closestTarget"/></goto></execute></behaviour>
  <behaviour name="chase63"><init><target_list src="World::videoObjects"/></init><applicability value="1"/>
    <execute><goto><reference_position reference="closestTarget"/></goto></execute></behaviour>
  <behaviour name="chase64"><init><target_list src="World::videoObjects"/></init><applicability value="1"/>
    <execute><goto><reference_position reference="closestTarget"/></goto></execute></behaviour>
</behaviours>
