<?xml version="1.0" encoding="UTF-8"?>
<!--
  Defaults every shipped configuration includes: the thesis's field (2740 x 1520 mm, corner origin,
  their goal at x = 2740 spanning y = 435..1085), its robot kinds, the task manager's weights, the
  perceptual filter, control timing and the simulator's vision model. docs/configuration.md lists
  every attribute with its unit and default.
-->
<archangel>
  <field length="2740" width="1520" goal_width="650" goal_depth="180"
         robot_radius="90" obstacle_radius="100" ball_radius="40"
         kicker_kickoff_x="1120" kicker_kickoff_y="760" goalkeeper_kickoff_x="150" goalkeeper_kickoff_y="760"/>
  <!-- activation = A * applicability + B * reward (thesis equation 3.1) -->
  <task_manager weight_applicability="1" weight_reward="0.5" hysteresis="0.05"/>
  <perception lost_timeout_ms="250" ball_hold_ms="500" velocity_window="6"/>
  <control period_us="10000" vision_timeout_ms="200" overrun="skip" priority="80"/>
  <!-- a low-grade camera mounted at an angle (thesis 4.2): 30 frames/s, occlusion, noise -->
  <simulation physics_hz="1000" vision_hz="30" vision_latency_ms="30" position_noise_mm="2"
              orientation_noise_deg="0.5" dropout="0.02" occlusion="true"
              camera_x="1370" camera_y="-1200" camera_height="2500" robot_height="150"
              ball_rolling_friction="300" ball_restitution="0.3" wall_restitution="0.6"/>

  <!-- The Lego Mindstorm robots: holonomic, no kicker (a kick is a burst of driving). -->
  <robot_kind name="lego" drive="holonomic" radius="90" max_speed="1000" max_accel="2000"
              max_omega="4" max_alpha="20" turn_gain="5" goto_tolerance="20" kick_ms="150">
    <offsets closeBehind="140" behind="160" farBehind="300" closeInFront="140" inFront="160" farInFront="300"/>
    <probability veryLow="0.1" low="0.3" medium="0.5" high="0.7" veryHigh="0.9"
                 alignment_tolerance_deg="15" facing_tolerance_deg="30"/>
    <!-- Local repulsion only: the path planner routes around what is in the way, and motion brakes
         before any contact, so the fields just smooth the path. -->
    <potential_fields attraction_gain="4" obstacle_gain="300" obstacle_range="120" robot_gain="300"
                      robot_range="120" ball_gain="400" ball_range="120" wall_gain="200" wall_range="80"
                      tangential="0.8" avoid_ball="false" avoid_obstacles="true" avoid_robots="true"/>
  </robot_kind>

  <!-- The IR tanks: differential, a quarter of the Lego robots' size, cannot turn on the spot. -->
  <robot_kind name="tank" drive="differential" radius="50" max_speed="500" max_accel="1000"
              max_omega="3" max_alpha="15" min_turn_radius="120" turn_gain="4" goto_tolerance="20" kick_ms="200">
    <offsets closeBehind="90" behind="110" farBehind="220" closeInFront="90" inFront="110" farInFront="220"/>
  </robot_kind>

  <!-- SSL-style robots with a kicker (grSim). A kicker sends the ball along the robot's heading,
       not along the line from the robot through the ball as a Lego robot's push does, so
       <shot_on_goal checkFacingGoal> must hold the heading close to that line: at 8 degrees,
       probability "high" (0.7) means within 2.4 degrees, 115 mm over the field's length, inside
       the 285 mm either side of the goal's centre that the mouth leaves the ball. At the Lego
       kind's 30 degrees (9 at "high") a shot could leave past the post and rebound the length of
       this walled field into our own goal: 45 own goals over goal_scoring_ssl's seeds 1 to 20, 5
       now (and 73.2 goals a run on average, 69.7 before). -->
  <robot_kind name="ssl" drive="holonomic" radius="90" max_speed="2000" max_accel="3000" max_omega="6"
              kicker="true" kick_speed="4000" kick_ms="100">
    <probability facing_tolerance_deg="8"/>
  </robot_kind>
</archangel>
