<?xml version="1.0" encoding="UTF-8"?>
<!-- Seed for fuzz_config_xml: a daemon configuration with no include (the fuzzer reads it alone),
     robots of every link type, two sharing a sender. -->
<archangel>
  <field length="2740" width="1520" goal_width="650" goal_depth="180"
         robot_radius="90" obstacle_radius="100" ball_radius="40"
         kicker_kickoff_x="1120" kicker_kickoff_y="760" goalkeeper_kickoff_x="150" goalkeeper_kickoff_y="760"/>
  
  <task_manager weight_applicability="1" weight_reward="0.5" hysteresis="0.05"/>
  <perception lost_timeout_ms="250" ball_hold_ms="500" velocity_window="6"/>
  <control period_us="10000" vision_timeout_ms="200" standstill_warning_ms="2000" overrun="skip" priority="80"/>
  
  <simulation physics_hz="1000" vision_hz="30" vision_latency_ms="30" position_noise_mm="2"
              orientation_noise_deg="0.5" dropout="0.02" occlusion="true"
              camera_x="1370" camera_y="-1200" camera_height="2500" robot_height="150"
              ball_rolling_friction="300" ball_restitution="0.3" wall_restitution="0.6"/>

  
  <robot_kind name="lego" drive="holonomic" radius="90" max_speed="1000" max_accel="2000"
              max_omega="4" max_alpha="20" turn_gain="5" goto_tolerance="20" kick_ms="150">
    <offsets closeBehind="140" behind="160" farBehind="300" closeInFront="140" inFront="160" farInFront="300"/>
    <probability veryLow="0.1" low="0.3" medium="0.5" high="0.7" veryHigh="0.9"
                 alignment_tolerance_deg="15" facing_tolerance_deg="30"/>
    
    <potential_fields attraction_gain="4" obstacle_gain="300" obstacle_range="120" robot_gain="300"
                      robot_range="120" ball_gain="400" ball_range="120" wall_gain="200" wall_range="80"
                      tangential="0.8" avoid_ball="false" avoid_obstacles="true" avoid_robots="true"/>
  </robot_kind>

  
  <robot_kind name="tank" drive="differential" radius="50" max_speed="500" max_accel="1000"
              max_omega="3" max_alpha="15" min_turn_radius="120" turn_gain="4" goto_tolerance="20" kick_ms="200">
    <offsets closeBehind="90" behind="110" farBehind="220" closeInFront="90" inFront="110" farInFront="220"/>
  </robot_kind>

  
  <robot_kind name="ssl" drive="holonomic" radius="90" max_speed="2000" max_accel="3000" max_omega="6"
              kicker="true" kick_speed="4000" kick_ms="100"/>

  <vision source="udp" address="127.0.0.1" port="10020" camera_silent_ms="1000"/>
  <robot name="passer" team="blue" id="0" kind="lego" root="shooting">
    <link type="power_functions" device="/dev/lirc0" channel="0" interval_ms="20" sender="ir"/>
  </robot>
  <robot name="receiver" team="blue" id="1" kind="lego" root="raceTrack">
    <link type="power_functions" device="/dev/lirc0" channel="2" interval_ms="20" sender="ir"/>
  </robot>
  <robot name="bridge" team="yellow" id="2" kind="tank" root="missing">
    <link type="serial" device="/dev/ttyUSB0" baud="115200"/>
  </robot>
  <robot name="tower" team="yellow" id="3" kind="lego">
    <link type="rcx" device="/dev/ttyUSB1" interval_ms="100"/>
  </robot>
  <robot name="sim" team="yellow" id="4" kind="ssl" root="shooting">
    <link type="grsim" address="127.0.0.1" port="20011"/>
  </robot>
</archangel>
