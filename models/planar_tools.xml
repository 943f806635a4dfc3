<!--
  The planar tool-use world of Forestier & Oudeyer (CogSci 2016), docs/model.md#the-world and docs/model.md#the-mujoco-world.

  Everything moves in the z = 0 plane: the sites that the rules read (gripper, handles,
  magnets) and the ball centre are at z = 0, the geoms are only drawn at small z offsets so
  that the top-down camera shows arm over sticks over boxes.

  Arm: hinges about z; joint value 0 points the segment along +y (the rest pose points
  straight up). Command q in [-1, 1] is in units of pi: each position actuator's target is
  pi * q rad (gain kp * pi, bias -kp * qpos - kv * qvel).
  Gripper: two slide fingers, one position actuator each (both get the gripper command g;
  opening per finger 0.02 (g + 1)). Open when g >= 0, read by the task from the command.
  Sticks and ball: slide x, slide y, hinge z. The stick hinges carry ref = the rest angle,
  so their qpos is the absolute stick angle in rad; the slides' qpos is the displacement
  of the handle (ball centre) from its rest position.
  Welds (inactive here, switched on and placed by hacob_mj.envs.mujoco_rules):
  grasp1/grasp2 hold a stick at the gripper, magnet1/magnet2 hold the ball on a magnet.

  Physics settings (ours to choose, docs/model.md#the-mujoco-world), chosen for tracking and speed:
  h = 0.04 / 3 s, 3 substeps per control step (custom numeric hacob_substeps), so a
  control step lasts 0.04 s, the DMP dt (2 substeps lose the stick angle on fast turns:
  the weld's rotation error is linearised; 4 cost 25 % more for no visible gain).
  Semi-implicit Euler with every gain explicit, so that the constraint solver
  predicts the arm's motion exactly as it is integrated (implicit
  damping plus welds to light bodies is unstable). Servos are deadbeat per substep:
  kp = A / h^2, kv = A / h with A the joint armature (1 for the arm, 0.01 per finger):
  with inertia exactly A the error to a new target is gone after one substep; the links,
  fingers, sticks and ball are light (masses 1e-5 to 1e-3) so that the true inertia is
  A (1 + eps) with eps ~ 1e-3 and the error still shrinks ~30x per substep. Welds use
  direct stiffness/damping (negative solref) k = 1/h^2, b = 1/h with impedance 0.9999:
  deadbeat too. Measured against the kinematic model: hand samples within ~1e-5, magnets
  within ~2e-4 (tests/test_fidelity.py). The world checks these relations when it loads
  this file (hacob_mj/envs/deadbeat.py): change the timestep or an armature and the gains
  must follow, or loading fails naming the numbers needed. No warm start (the solve is one Newton step) and no
  island discovery (one island): both measured slightly faster.
  No gravity, no contacts (contype = conaffinity = 0 and the contact flag off). Dampers,
  Euler damping, refsafe and sensors are off: the model has none, or none they act on
  (welds with direct solref), so only the cost changes; and with no weld on, the rules
  switch the constraint stage off (mujoco_rules.welds_only_constraints).
  Sleeping (flag sleep, and sleep="init" on the sticks and the ball): the sticks and the
  ball start asleep, a grasp wakes them, and they sleep again after 10 steps at rest, so
  their 9 dofs are skipped while nothing holds them. A free stick has exactly zero
  velocity (the rules zero it on release) and no force acts on it, so this changes no bit
  of any outcome (tests/test_fidelity.py), only the cost of a step.
-->
<mujoco model="planar_tools">
  <compiler angle="radian" autolimits="true"/>

  <option timestep="0.013333333333333334" gravity="0 0 0" integrator="Euler">
    <flag contact="disable" frictionloss="disable" gravity="disable" spring="disable" island="disable" warmstart="disable" damper="disable" eulerdamp="disable" refsafe="disable" sensor="disable" sleep="enable"/>
  </option>

  <custom>
    <numeric name="hacob_substeps" data="3"/>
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
    <equality solref="-5625 -75" solimp="0.9999 0.9999 0.001 0.5 2"/>
    <default class="arm_joint">
      <joint type="hinge" axis="0 0 1" armature="1" range="-3.25 3.25" limited="false"/>
    </default>
    <default class="arm_servo">
      <general ctrlrange="-1 1" ctrllimited="true" biastype="affine"
               gainprm="17671.458676442588" biasprm="0 -5625 -75"/>
    </default>
    <default class="finger">
      <joint type="slide" armature="0.01" range="0 0.04" limited="false"/>
      <geom type="box" size="0.006 0.035 0.006" mass="0.00001" material="gripper"/>
    </default>
    <default class="finger_servo">
      <general ctrlrange="-1 1" ctrllimited="true" biastype="affine"
               gainprm="1.125" biasprm="1.125 -56.25 -0.75"/>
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
      <joint name="stick1_x" class="planar_x"/>
      <joint name="stick1_y" class="planar_y"/>
      <joint name="stick1_rot" class="planar_rot" ref="2.356194490192345"/>
      <geom name="stick1" type="capsule" fromto="0 0 0.02 -0.42426406871192845 0.4242640687119285 0.02"
            size="0.015" mass="0.0001" material="stick1"/>
      <geom name="handle1" type="sphere" size="0.025" pos="0 0 0.02" mass="0.00001" material="handle"/>
      <geom name="magnet1" type="sphere" size="0.025" pos="-0.42426406871192845 0.4242640687119285 0.02"
            mass="0.00001" material="magnet"/>
      <site name="handle1" euler="0 0 2.356194490192345" size="0.02"/>
      <site name="magnet1" pos="-0.42426406871192845 0.4242640687119285 0" size="0.02"/>
    </body>

    <!-- stick 2 (short): length 0.3, handle at (0.75, 0.25), angle 0.25 pi -->
    <body name="stick2" sleep="init" pos="0.75 0.25 0">
      <joint name="stick2_x" class="planar_x"/>
      <joint name="stick2_y" class="planar_y"/>
      <joint name="stick2_rot" class="planar_rot" ref="0.7853981633974483"/>
      <geom name="stick2" type="capsule" fromto="0 0 0.02 0.21213203435596426 0.21213203435596426 0.02"
            size="0.015" mass="0.0001" material="stick2"/>
      <geom name="handle2" type="sphere" size="0.025" pos="0 0 0.02" mass="0.00001" material="handle"/>
      <geom name="magnet2" type="sphere" size="0.025" pos="0.21213203435596426 0.21213203435596426 0.02"
            mass="0.00001" material="magnet"/>
      <site name="handle2" euler="0 0 0.7853981633974483" size="0.02"/>
      <site name="magnet2" pos="0.21213203435596426 0.21213203435596426 0" size="0.02"/>
    </body>

    <!-- the ball (yellow), at (0, 1.2) -->
    <body name="ball" sleep="init" pos="0 1.2 0">
      <joint name="ball_x" class="planar_x"/>
      <joint name="ball_y" class="planar_y"/>
      <joint name="ball_rot" class="planar_rot"/>
      <geom name="ball" type="sphere" size="0.05" pos="0 0 0.03" mass="0.0001" material="ball"/>
    </body>
  </worldbody>

  <equality>
    <weld name="grasp1" body1="segment3" body2="stick1" active="false"/>
    <weld name="grasp2" body1="segment3" body2="stick2" active="false"/>
    <weld name="magnet1" body1="stick1" body2="ball" active="false"/>
    <weld name="magnet2" body1="stick2" body2="ball" active="false"/>
  </equality>

  <actuator>
    <general name="joint1" class="arm_servo" joint="joint1"/>
    <general name="joint2" class="arm_servo" joint="joint2"/>
    <general name="joint3" class="arm_servo" joint="joint3"/>
    <general name="gripper" class="finger_servo" joint="finger_left"/>
    <general name="gripper_right" class="finger_servo" joint="finger_right"/>
  </actuator>
</mujoco>
