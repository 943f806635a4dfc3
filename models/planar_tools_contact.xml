<!--
  The planar tool-use world with tool use through contact: the sticks push the ball.

  Everything but the ball and the physics settings below is models/planar_tools.xml (its
  header explains the arm, the gripper, the sticks, the grasp welds and the sites the
  rules read), and hacob_mj/envs/planar_contact.py reuses that world's code. The ball has
  no magnet weld and there is no magnet rule: the ball moves only when a stick's geoms
  touch it. Every number here is derived from the arm's speed, the geometry or the
  deadbeat relations; none was chosen by looking at a learning curve. The world checks
  them when it loads this file (hacob_mj/envs/deadbeat.py for the servos and welds,
  planar_contact.check_contact_model for the rest) and names the number that is wrong.

  Timestep: h = 0.04 / 68 s = 1/1700 s, 68 substeps per control step (custom numeric
  hacob_substeps), so that no stick can pass through the ball between two collision
  checks. The joint targets ramp across the substeps of a control step (the world does
  it, planar_contact.py): a deadbeat servo reaches any target in one substep, so without
  the ramp a held stick would jump a whole control step's way (up to 1.8 m) at once. With
  it, the fastest any point of a held stick moves is 102.0 m/s: measured on the ramped
  joint paths of 100 000 random motor vectors (forestier2017, the fastest of the three
  DMP sets; pydmps2014 37.9, explauto2016 39.7), as if stick 1, the longer, were held from
  step 2, the first a grasp allows (held in grasping episodes: 75.0; in ball-moving
  ones: 48.3). At 102 m/s a stick moves 0.060 m per substep, less than ball radius +
  stick radius = 0.05 + 0.015 = 0.065 m: its axis cannot pass the ball's centre unseen,
  and the contact pushes the ball the way the stick moves (tests/test_contact_world.py
  sweeps a stick through the ball at that speed). The load check allows up to 110.5 m/s.
  Servos and welds follow the timestep as in planar_tools (deadbeat: kp = A / h^2 =
  2 890 000, kv = A / h = 1700 for the arm's armature A = 1; 28 900 and 17 for the fingers'
  0.01; welds solref = -1 / h^2, -1 / h), so the arm ends every control step where
  planar_tools' does (hand samples within 1e-5 of it, tests/test_contact_world.py).
  Coarse until the first grasp (custom numeric hacob_coarse_substeps = 3): before an
  episode's first grasp nothing but the arm moves (the sticks and the ball asleep at rest,
  no weld on, the arm's geoms touch nothing), so no contact can happen and the fine
  timestep buys nothing. Those control steps run at planar_tools' settings: h = 0.04 / 3 s
  and the deadbeat gains of that timestep, derived from the ones below by kp, gain, weld
  stiffness ~ 1 / h^2 and kv, weld damping ~ 1 / h (kp = 5625, kv = 75, gainprm =
  pi x 5625 for the arm; 56.25, 0.75, gainprm and offset 1.125 for the fingers; welds
  -5625 -75: models/planar_tools.xml's numbers), checked deadbeat at load. From the
  grasp on, each control step runs at the settings below if a stick may touch the ball
  during it, at the coarse ones if none can (a bound on how far the sticks and the ball
  can move in the step: hacob_mj/envs/ball_clearance.py; docs/contact.md#fine-only-near-the-ball);
  the coarse damping is derived from the one below so that a coasting ball travels as
  far at either timestep. The contacts' solref below is the fine timestep's only: no
  contact happens in a coarse step.
  The cost: 68 physics steps for each control step near the ball, where planar_tools
  takes 3 (docs/contact.md has the episodes per second).

  Contacts (contype / conaffinity): the stick geoms (capsule, handle and magnet spheres)
  have contype 2, the ball conaffinity 2, everything else 0 and 0: a stick touches the
  ball and nothing else (not the other stick, not the arm), the ball touches only the
  sticks (checked at load). The arm's geoms cannot touch the ball, and the ball at rest is
  out of the arm's reach anyway (stretched, the arm reaches 1.07 from its base, fingers
  included; the load check's bound, with the fingers' slide range added, is 1.11; the
  ball's edge is 1.15 from it), so any motion of the ball is a stick's. The ball's geom is drawn in the sticks' plane (z = 0.02) so that contact
  normals lie in the plane of the slide joints.
  condim 1: frictionless contacts. A stick moves the ball by pushing along the contact
  normal; tangential friction would spin the ball (a hinge and its damping to add) and add
  constraint rows for an effect the outcome does not see.
  solref = (2 h, 1): the stiffest time constant MuJoCo's soft contacts are stable with
  (refsafe's floor, checked at load), critically damped, so a push does not bounce;
  solimp 0.99: the contact imposes 99 % of that reference acceleration, so the ball takes
  the stick's normal speed within one substep and the penetration stops growing (the
  default 0.9-0.95 lets 5-10 % of each substep's advance through). The price of a
  discrete contact: the first substep of a contact may find the stick up to 0.06 m deep
  in the ball, and pushing it out adds to the ball's speed. Swept at 102 m/s where it
  meets the ball (126 m/s at its tip), a stick was 0.058 m deep at most and the ball left
  at up to 159 m/s (it also slides out along the frictionless stick).

  Masses: as in planar_tools (sticks 1.2e-4, ball 1e-4): light beside the arm's armature,
  so the arm does not feel what it pushes (deadbeat.extra_inertia counts them).
  Damping (flag damper on): the table's friction on the ball and on the sticks, as a
  viscous drag with one time constant tau = 0.05 s on every dof (damping = the dof's
  inertia / tau: 0.002 on the ball's slides, 0.0024 on a stick's, 3.163e-4 and 8.03e-5
  on the sticks' hinges about their handles). Speed decays as exp(-t / tau): a push
  coasts v tau, 0.125 m at 2.5 m/s (the median speed a stick gives the ball in grasping
  episodes), of the order of a box (0.2 m); the fastest (2 x 102 m/s, the elastic bound)
  is under 1e-3 m/s after tau ln(204 / 1e-3) = 0.61 s. Viscous rather than dry friction
  (frictionloss): it is explicit (no constraint rows) and its settling time is exact;
  h / tau = 0.012, so explicit Euler damping is accurate (Euler damping stays off, as in
  planar_tools: implicit damping that the constraint solver does not see is unstable
  with welds to light bodies). A released stick is stopped by the rules, as in
  planar_tools; one the ball hits slides and stops like the ball.
  Settling: after the 50 control steps the world steps on with the commands held at their
  last values until every ball and stick dof moves slower than 1e-3 m/s (rad/s), at most
  25 control steps (1 s; the load check requires the slowest tau to settle the fastest
  push within it).
  The ball has slide x and y only: frictionless contacts exert no torque on it.

  Kept from planar_tools: no gravity, Euler, no warm start, no island discovery, refsafe,
  sensors, spring and frictionloss off. Sleeping: the sticks and the ball start asleep;
  a contact with an awake stick wakes the ball (MuJoCo wakes sleeping trees on contact),
  and they sleep again after 10 steps under sleep_tolerance (1e-3, the rest speed). With
  contacts possible the constraint stage stays on (mujoco_rules.welds_only_constraints).
-->
<mujoco model="planar_tools_contact">
  <compiler angle="radian" autolimits="true"/>

  <option timestep="0.0005882352941176471" gravity="0 0 0" integrator="Euler">
    <flag frictionloss="disable" gravity="disable" spring="disable" island="disable" warmstart="disable" eulerdamp="disable" refsafe="disable" sensor="disable" sleep="enable"/>
  </option>

  <custom>
    <numeric name="hacob_substeps" data="68"/>
    <!-- until the first grasp: planar_tools' 3 substeps (the header says why) -->
    <numeric name="hacob_coarse_substeps" data="3"/>
  </custom>

  <visual>
    <global offwidth="640" offheight="640"/>
    <headlight ambient="0.5 0.5 0.5" diffuse="0.5 0.5 0.5"/>
  </visual>

  <asset>
    <texture name="floor" type="2d" builtin="checker" rgb1="0.96 0.96 0.96" rgb2="0.92 0.92 0.92"
             width="256" height="256"/>
    <material name="floor" texture="floor" texrepeat="8 8"/>
    <material name="arm" rgba="0.25 0.25 0.25 1"/>
    <material name="joint" rgba="0.1 0.1 0.1 1"/>
    <material name="gripper" rgba="0.45 0.45 0.45 1"/>
    <!-- Fig. 6 of the paper: blue = long stick (stick 1), red = short stick (stick 2) -->
    <material name="stick1" rgba="0.12 0.35 0.85 1"/>
    <material name="stick2" rgba="0.85 0.15 0.15 1"/>
    <material name="handle" rgba="0.1 0.1 0.1 1"/>
    <material name="magnet" rgba="0.55 0.55 0.55 1"/>
    <material name="ball" rgba="1.0 0.85 0.0 1"/>
    <material name="box" rgba="0.55 0.4 0.25 0.6"/>
  </asset>

  <default>
    <geom contype="0" conaffinity="0" group="1"/>
    <site group="3" rgba="1 0 1 0.5"/>
    <equality solref="-2890000 -1700" solimp="0.9999 0.9999 0.001 0.5 2"/>
    <default class="arm_joint">
      <joint type="hinge" axis="0 0 1" armature="1" range="-3.25 3.25" limited="false"/>
    </default>
    <default class="arm_servo">
      <general ctrlrange="-1 1" ctrllimited="true" biastype="affine"
               gainprm="9079202.768874502" biasprm="0 -2890000 -1700"/>
    </default>
    <default class="finger">
      <joint type="slide" armature="0.01" range="0 0.04" limited="false"/>
      <geom type="box" size="0.006 0.035 0.006" mass="0.00001" material="gripper"/>
    </default>
    <default class="finger_servo">
      <general ctrlrange="-1 1" ctrllimited="true" biastype="affine"
               gainprm="578" biasprm="578 -28900 -17"/>
    </default>
    <default class="planar_x">
      <joint type="slide" axis="1 0 0"/>
    </default>
    <default class="planar_y">
      <joint type="slide" axis="0 1 0"/>
    </default>
    <default class="planar_rot">
      <joint type="hinge" axis="0 0 1"/>
    </default>
    <default class="stick_geom">
      <geom contype="2" conaffinity="0" condim="1" solref="0.0011764705882352942 1" solimp="0.99 0.99 0.001 0.5 2"/>
    </default>
    <default class="ball_geom">
      <geom contype="0" conaffinity="2" condim="1" solref="0.0011764705882352942 1" solimp="0.99 0.99 0.001 0.5 2"/>
    </default>
    <default class="box">
      <geom type="box" size="0.1 0.1 0.005" material="box"/>
    </default>
  </default>

  <worldbody>
    <camera name="top" pos="0 0.45 4.4" fovy="50"/>
    <geom name="floor" type="plane" pos="0 0.45 -0.08" size="2.4 2.4 0.1" material="floor" group="0"/>

    <!-- the ten boxes of docs/model.md#the-world (static, numbered by their order here) -->
    <geom name="box1" class="box" pos="-1.4 0.0 -0.05"/>
    <geom name="box2" class="box" pos="-1.1 1.1 -0.05"/>
    <geom name="box3" class="box" pos="0.0 1.4 -0.05"/>
    <geom name="box4" class="box" pos="1.1 1.1 -0.05"/>
    <geom name="box5" class="box" pos="1.4 0.0 -0.05"/>
    <geom name="box6" class="box" pos="-0.9 0.0 -0.05"/>
    <geom name="box7" class="box" pos="-0.6 0.6 -0.05"/>
    <geom name="box8" class="box" pos="0.0 0.9 -0.05"/>
    <geom name="box9" class="box" pos="0.6 0.6 -0.05"/>
    <geom name="box10" class="box" pos="0.9 0.0 -0.05"/>

    <!-- the arm: base fixed at the origin, segments 0.5 / 0.3 / 0.2 -->
    <geom name="base" type="cylinder" size="0.05 0.01" pos="0 0 0.02" material="joint"/>
    <body name="segment1">
      <joint name="joint1" class="arm_joint"/>
      <geom name="segment1" type="capsule" fromto="0 0 0.04 0 0.5 0.04" size="0.02" mass="0.001" material="arm"/>
      <body name="segment2" pos="0 0.5 0">
        <joint name="joint2" class="arm_joint"/>
        <geom name="joint2" type="cylinder" size="0.03 0.005" pos="0 0 0.06" mass="0.0001" material="joint"/>
        <geom name="segment2" type="capsule" fromto="0 0 0.04 0 0.3 0.04" size="0.018" mass="0.001" material="arm"/>
        <body name="segment3" pos="0 0.3 0">
          <joint name="joint3" class="arm_joint"/>
          <geom name="joint3" type="cylinder" size="0.026 0.005" pos="0 0 0.06" mass="0.0001" material="joint"/>
          <geom name="segment3" type="capsule" fromto="0 0 0.04 0 0.2 0.04" size="0.016" mass="0.001" material="arm"/>
          <geom name="palm" type="box" size="0.05 0.006 0.006" pos="0 0.2 0.04" mass="0.0001" material="gripper"/>
          <!-- the hand: tip of the last segment; its x axis points along the segment -->
          <site name="gripper" pos="0 0.2 0" euler="0 0 1.5707963267948966" size="0.02"/>
          <body name="finger_left" pos="0 0.2 0.04">
            <joint name="finger_left" class="finger" axis="-1 0 0"/>
            <geom name="finger_left" class="finger" pos="-0.006 0.035 0"/>
          </body>
          <body name="finger_right" pos="0 0.2 0.04">
            <joint name="finger_right" class="finger" axis="1 0 0"/>
            <geom name="finger_right" class="finger" pos="0.006 0.035 0"/>
          </body>
        </body>
      </body>
    </body>

    <!-- stick 1 (long): length 0.6, handle at (-0.75, 0.25), angle 0.75 pi -->
    <body name="stick1" sleep="init" pos="-0.75 0.25 0">
      <joint name="stick1_x" class="planar_x" damping="0.0024"/>
      <joint name="stick1_y" class="planar_y" damping="0.0024"/>
      <joint name="stick1_rot" class="planar_rot" damping="0.0003163" ref="2.356194490192345"/>
      <geom name="stick1" class="stick_geom" type="capsule" fromto="0 0 0.02 -0.42426406871192845 0.4242640687119285 0.02"
            size="0.015" mass="0.0001" material="stick1"/>
      <geom name="handle1" class="stick_geom" type="sphere" size="0.025" pos="0 0 0.02" mass="0.00001" material="handle"/>
      <geom name="magnet1" class="stick_geom" type="sphere" size="0.025" pos="-0.42426406871192845 0.4242640687119285 0.02"
            mass="0.00001" material="magnet"/>
      <site name="handle1" euler="0 0 2.356194490192345" size="0.02"/>
      <site name="magnet1" pos="-0.42426406871192845 0.4242640687119285 0" size="0.02"/>
    </body>

    <!-- stick 2 (short): length 0.3, handle at (0.75, 0.25), angle 0.25 pi -->
    <body name="stick2" sleep="init" pos="0.75 0.25 0">
      <joint name="stick2_x" class="planar_x" damping="0.0024"/>
      <joint name="stick2_y" class="planar_y" damping="0.0024"/>
      <joint name="stick2_rot" class="planar_rot" damping="0.0000803" ref="0.7853981633974483"/>
      <geom name="stick2" class="stick_geom" type="capsule" fromto="0 0 0.02 0.21213203435596426 0.21213203435596426 0.02"
            size="0.015" mass="0.0001" material="stick2"/>
      <geom name="handle2" class="stick_geom" type="sphere" size="0.025" pos="0 0 0.02" mass="0.00001" material="handle"/>
      <geom name="magnet2" class="stick_geom" type="sphere" size="0.025" pos="0.21213203435596426 0.21213203435596426 0.02"
            mass="0.00001" material="magnet"/>
      <site name="handle2" euler="0 0 0.7853981633974483" size="0.02"/>
      <site name="magnet2" pos="0.21213203435596426 0.21213203435596426 0" size="0.02"/>
    </body>

    <!-- the ball (yellow), at (0, 1.2) -->
    <body name="ball" sleep="init" pos="0 1.2 0">
      <joint name="ball_x" class="planar_x" damping="0.002"/>
      <joint name="ball_y" class="planar_y" damping="0.002"/>
      <geom name="ball" class="ball_geom" type="sphere" size="0.05" pos="0 0 0.02" mass="0.0001" material="ball"/>
    </body>
  </worldbody>

  <equality>
    <weld name="grasp1" body1="segment3" body2="stick1" active="false"/>
    <weld name="grasp2" body1="segment3" body2="stick2" active="false"/>
  </equality>

  <actuator>
    <general name="joint1" class="arm_servo" joint="joint1"/>
    <general name="joint2" class="arm_servo" joint="joint2"/>
    <general name="joint3" class="arm_servo" joint="joint3"/>
    <general name="gripper" class="finger_servo" joint="finger_left"/>
    <general name="gripper_right" class="finger_servo" joint="finger_right"/>
  </actuator>
</mujoco>
