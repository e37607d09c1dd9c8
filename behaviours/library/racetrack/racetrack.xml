<?xml version="1.0" encoding="UTF-8"?>
<!DOCTYPE behaviour SYSTEM "../../archangel.dtd">
<!--
  Racetrack challenge (thesis 4.1, 4.3.1): path following around a track for a fixed number of
  laps. One behaviour, one state per checkpoint: go to the checkpoint, move on when within 60 mm
  of it, and draw the current target as a red 20 mm square (Figure 4.8).

  Reconstructed: the thesis shows only state1 (Figure 4.8) and the track as pictures (Figures 4.1,
  4.9-4.11). The other states are completed in the same pattern for the track of
  config/challenges/racetrack.xml: a loop around a central island (crossing it is a corner cut),
  with an obstacle on the lower and on the upper straight. As in Racetrack change No. 1, the
  checkpoint near each obstacle is split in two so the robot passes the obstacle on a straight
  line instead of turning next to it; Racetrack change No. 2 (a new track shape) is this track.
-->
<behaviour name="raceTrack">
  <draw_env>
    <!-- the island inside the track: entering it is a corner cut -->
    <pen colour="darkGray"/>
    <rect x="800" y="620" width="1140" height="280"/>
    <line x1="400" y1="300" x2="950" y2="400"/>
    <line x1="950" y1="400" x2="1790" y2="400"/>
    <line x1="1790" y1="400" x2="2340" y2="300"/>
    <line x1="2340" y1="300" x2="2340" y2="1220"/>
    <line x1="2340" y1="1220" x2="1790" y2="1120"/>
    <line x1="1790" y1="1120" x2="950" y2="1120"/>
    <line x1="950" y1="1120" x2="400" y2="1220"/>
    <line x1="400" y1="1220" x2="400" y2="300"/>
  </draw_env>
  <reward value="1"/>
  <applicability value="1"/>
  <execute initialState="leg1Start">
    <!-- checkpoint 1: bottom-left corner -->
    <state name="leg1Start">
      <draw_env>
        <pen colour="red"/>
        <rect x="390" y="290" width="20" height="20"/>
      </draw_env>
      <goto>
        <absolute_position x="400" y="300"/>
      </goto>
      <next_state name="leg1Split">
        <condition>
          <robot within="60">
            <absolute_position x="400" y="300"/>
          </robot>
        </condition>
      </next_state>
    </state>
    <!-- checkpoint 2: before the lower obstacle (Racetrack change No. 1 split this checkpoint) -->
    <state name="leg1Split">
      <draw_env>
        <pen colour="red"/>
        <rect x="940" y="390" width="20" height="20"/>
      </draw_env>
      <goto>
        <absolute_position x="950" y="400"/>
      </goto>
      <next_state name="leg1End">
        <condition>
          <robot within="60">
            <absolute_position x="950" y="400"/>
          </robot>
        </condition>
      </next_state>
    </state>
    <!-- checkpoint 3: after the lower obstacle -->
    <state name="leg1End">
      <draw_env>
        <pen colour="red"/>
        <rect x="1780" y="390" width="20" height="20"/>
      </draw_env>
      <goto>
        <absolute_position x="1790" y="400"/>
      </goto>
      <next_state name="leg2Start">
        <condition>
          <robot within="60">
            <absolute_position x="1790" y="400"/>
          </robot>
        </condition>
      </next_state>
    </state>
    <!-- checkpoint 4: bottom-right corner -->
    <state name="leg2Start">
      <draw_env>
        <pen colour="red"/>
        <rect x="2330" y="290" width="20" height="20"/>
      </draw_env>
      <goto>
        <absolute_position x="2340" y="300"/>
      </goto>
      <next_state name="leg2End">
        <condition>
          <robot within="60">
            <absolute_position x="2340" y="300"/>
          </robot>
        </condition>
      </next_state>
    </state>
    <!-- checkpoint 5: top-right corner -->
    <state name="leg2End">
      <draw_env>
        <pen colour="red"/>
        <rect x="2330" y="1210" width="20" height="20"/>
      </draw_env>
      <goto>
        <absolute_position x="2340" y="1220"/>
      </goto>
      <next_state name="leg3Split">
        <condition>
          <robot within="60">
            <absolute_position x="2340" y="1220"/>
          </robot>
        </condition>
      </next_state>
    </state>
    <!-- checkpoint 6: before the upper obstacle -->
    <state name="leg3Split">
      <draw_env>
        <pen colour="red"/>
        <rect x="1780" y="1110" width="20" height="20"/>
      </draw_env>
      <goto>
        <absolute_position x="1790" y="1120"/>
      </goto>
      <next_state name="leg3End">
        <condition>
          <robot within="60">
            <absolute_position x="1790" y="1120"/>
          </robot>
        </condition>
      </next_state>
    </state>
    <!-- checkpoint 7: after the upper obstacle -->
    <state name="leg3End">
      <draw_env>
        <pen colour="red"/>
        <rect x="940" y="1110" width="20" height="20"/>
      </draw_env>
      <goto>
        <absolute_position x="950" y="1120"/>
      </goto>
      <next_state name="leg4End">
        <condition>
          <robot within="60">
            <absolute_position x="950" y="1120"/>
          </robot>
        </condition>
      </next_state>
    </state>
    <!-- checkpoint 8: top-left corner -->
    <state name="leg4End">
      <draw_env>
        <pen colour="red"/>
        <rect x="390" y="1210" width="20" height="20"/>
      </draw_env>
      <goto>
        <absolute_position x="400" y="1220"/>
      </goto>
      <next_state name="leg1Start">
        <condition>
          <robot within="60">
            <absolute_position x="400" y="1220"/>
          </robot>
        </condition>
      </next_state>
    </state>
  </execute>
</behaviour>
