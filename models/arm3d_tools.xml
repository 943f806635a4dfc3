<!--
  The 3-D tool-use world (hacob_mj/envs/arm3d_spec.py, docs/arm3d.md): the paper's
  experiment on a table. z is up; the table top is z = 0.

  Arm: a base turning about z (joint1, yaw) carries a column; at SHOULDER_HEIGHT = 0.2 three
  pitch joints (joint2-4, hinges about the base's y axis) carry segments 0.5 / 0.3 / 0.2.
  All joints at 0: the arm points straight up. Positive pitch leans the arm towards the
  base's +x; positive yaw turns +x towards +y (the ball is at yaw 0.5 pi). Command q in
  [-1, 1] is in units of pi: each position actuator's target is pi * q rad.
  Gripper: two slide fingers, one position actuator each (both get the gripper command g;
  opening per finger 0.02 (g + 1)). Open when g >= 0, read by the rules from the command.
  The hand is the site "gripper" at the tip of the last segment; its x axis points along
  the segment: a grasped stick is aligned with it.
  Sticks: free bodies lying on the table (axis at z = 0.015), the stick along the body's
  x axis from the handle (body origin, site "handleN") to the magnet (site "magnetN").
  Ball: a free body hanging 1.2 above the shoulder, on the arm's rest axis (the 2D ball
  lies on the rest axis 1.2 from the base), like an infant's crib mobile: the hand at rest
  is 0.2 below it and cannot touch it; either stick can.
  Welds (inactive here, switched on and placed by hacob_mj.envs.mujoco_rules /
  arm3d_mujoco): grasp1/grasp2 hold a stick at the gripper, magnet1/magnet2 the ball on a
  magnet.

  Physics as in planar_tools.xml (see there why: Euler with explicit gains, deadbeat
  servos kp = A / h^2, kv = A / h with armature A, light links, deadbeat welds solref
  -1/h^2 -1/h, checked at load by hacob_mj/envs/deadbeat.py), but with a smaller timestep
  and a ramp of the joint targets, because a held stick here turns about axes that do
  not commute:
  - h = 0.04 / 12 s = 1/300 s, 12 substeps per control step (0.04 s, the DMP dt;
    custom numeric hacob_substeps); servos kp = 90 000, kv = 300 for the arm's armature
    1, kp = 900, kv = 3 for the fingers' 0.01; welds solref = -90000 -300.
  - hacob_ramp_substeps = 10 (hacob_mj/envs/mujoco_world.py applies it): each arm joint's
    target moves linearly from the last control step's command to this one over
    substeps 1-10 and holds it for substeps 11 (the deadbeat servo stops the arm there)
    and 12 (with nothing moving, the welds put a held stick and a caught ball back on
    the hand's pose before the rules and the outcome read them); the gripper's command
    stays a step (its sign is the gripper state). Each control step still ends on its
    command: the hand is where the commands put it, as with 3 substeps.
  Why: a deadbeat servo reaches any target in one substep, so without a ramp the hand
  turns a whole control step's way within one physics step. A stick welded to it is a
  free body, integrated as one rotation about one axis per step, while the hand turns
  about z (yaw) and about its own turning y axis (pitch), which do not commute; the weld's
  correction (its reference acceleration includes the velocity-product term J'(q) qdot)
  then overshoots, and past about 0.9 rad of hand turn per physics step the stick's spin
  grows without bound until MuJoCo stops (mjWARN_BADQACC at a stick's rotational dof).
  In the plane every joint turns about z, the turns commute and the stick's hinge follows
  the hand exactly: planar_tools.xml keeps 3 substeps without a ramp. With 3 substeps
  and no ramp this world failed (a stick held through a sustained turn of 1.5 rad per
  control step diverged; the default DMP, forestier2017, turns the hand by up to 3.6
  rad per control step, pydmps2014 and explauto2016 by up to 2.1). Measured: the fastest
  turn of the hand while a stick can be held (control steps 2-49, 200 000 random motor
  vectors) is 3.6 rad per control step (forestier2017), and at most 4.31 rad from each
  joint's fastest change (1.362 rad per step: sqrt(1.362^2 + (3 x 1.362)^2)); over 10
  ramp substeps that is 0.36 (0.43) rad per physics step, under half the divergence.
  A stick held through a sustained turn ends each control step within 4e-5 of the
  rules' pose at 0.43 rad per physics step, 4e-4 at 0.54 (1.5 times the fastest rate:
  tests/test_arm3d.py checks 1e-3), 1e-2 at 0.65, 0.3 at 0.8. The cost: 12 physics
  steps per control step where 3 sufficed before (an episode takes about 3.4 times as
  long).
  The free bodies get explicit, isotropic inertias so that the rotation about a stick's
  own axis is not nearly massless.
  The same speed flags and constraint switching as planar_tools.xml.
  No contacts (the reference has none; the arm may pass through the table) and no gravity:
  the rules say a released stick stays where it is and the ball stays where it is until a
  magnet catches it; with gravity and no contacts they would fall through the table.
-->
<mujoco model="arm3d_tools">
  <compiler angle="radian" autolimits="true"/>

  <option timestep="0.0033333333333333335" gravity="0 0 0" integrator="Euler">
    <flag contact="disable" frictionloss="disable" gravity="disable" spring="disable" island="disable" warmstart="disable" damper="disable" eulerdamp="disable" refsafe="disable" sensor="disable" sleep="enable"/>
  </option>

  <custom>
    <numeric name="hacob_substeps" data="12"/>
    <numeric name="hacob_ramp_substeps" data="10"/>
  </custom>

  <visual>
    <global offwidth="800" offheight="800"/>
    <headlight ambient="0.45 0.45 0.45" diffuse="0.5 0.5 0.5"/>
  </visual>

  <asset>
    <texture name="sky" type="skybox" builtin="flat" rgb1="1 1 1" rgb2="1 1 1" width="16" height="16"/>
    <texture name="table" type="2d" builtin="checker" rgb1="0.9 0.9 0.88" rgb2="0.84 0.84 0.82"
             width="256" height="256"/>
    <material name="table" texture="table" texrepeat="10 10"/>
    <material name="arm" rgba="0.25 0.25 0.25 1"/>
    <material name="joint" rgba="0.1 0.1 0.1 1"/>
    <material name="gripper" rgba="0.45 0.45 0.45 1"/>
    <!-- Fig. 6 of the paper: blue = long stick (stick 1), red = short stick (stick 2) -->
    <material name="stick1" rgba="0.12 0.35 0.85 1"/>
    <material name="stick2" rgba="0.85 0.15 0.15 1"/>
    <material name="handle" rgba="0.1 0.1 0.1 1"/>
    <material name="magnet" rgba="0.55 0.55 0.55 1"/>
    <material name="ball" rgba="1.0 0.85 0.0 1"/>
    <material name="box" rgba="0.55 0.4 0.25 0.45"/>
  </asset>

  <default>
    <geom contype="0" conaffinity="0" group="1"/>
    <site group="3" rgba="1 0 1 0.5"/>
    <equality solref="-90000 -300" solimp="0.9999 0.9999 0.001 0.5 2"/>
    <default class="yaw">
      <joint type="hinge" axis="0 0 1" armature="1" limited="false"/>
    </default>
    <default class="pitch">
      <joint type="hinge" axis="0 1 0" armature="1" limited="false"/>
    </default>
    <default class="arm_servo">
      <general ctrlrange="-1 1" ctrllimited="true" biastype="affine"
               gainprm="282743.33882308134" biasprm="0 -90000 -300"/>
    </default>
    <default class="finger">
      <joint type="slide" armature="0.01" limited="false"/>
      <geom type="box" size="0.006 0.006 0.035" mass="0.00001" material="gripper"/>
    </default>
    <default class="finger_servo">
      <general ctrlrange="-1 1" ctrllimited="true" biastype="affine"
               gainprm="18" biasprm="18 -900 -3"/>
    </default>
    <default class="box">
      <geom type="box" size="0.1 0.1 0.1" material="box"/>
    </default>
  </default>

  <worldbody>
    <!-- an oblique view from behind the arm, and a top view of the table -->
    <camera name="view" pos="1.5 -3.6 2.9" xyaxes="0.9231 0.3846 0 -0.2046 0.4910 0.8468" fovy="45"/>
    <camera name="top" pos="0 0 5.6" fovy="45"/>
    <light pos="0 0 4" dir="0 0 -1" directional="true" diffuse="0.4 0.4 0.4"/>
    <geom name="table" type="box" pos="0 0 -0.02" size="2 2 0.02" material="table" group="0"/>

    <!-- the ten boxes (0.2 x 0.2 x 0.2 on the table, numbered by their order here; the
         sticks lie along x, the boxes around them) -->
    <geom name="box1" class="box" pos="-0.7 0.7 0.1"/>
    <geom name="box2" class="box" pos="0.0 0.6 0.1"/>
    <geom name="box3" class="box" pos="0.0 1.0 0.1"/>
    <geom name="box4" class="box" pos="0.0 1.4 0.1"/>
    <geom name="box5" class="box" pos="0.7 0.7 0.1"/>
    <geom name="box6" class="box" pos="0.7 -0.7 0.1"/>
    <geom name="box7" class="box" pos="0.0 -0.6 0.1"/>
    <geom name="box8" class="box" pos="0.0 -1.0 0.1"/>
    <geom name="box9" class="box" pos="0.0 -1.4 0.1"/>
    <geom name="box10" class="box" pos="-0.7 -0.7 0.1"/>

    <!-- the arm -->
    <geom name="pedestal" type="cylinder" size="0.07 0.01" pos="0 0 0.01" material="joint"/>
    <body name="base">
      <joint name="joint1" class="yaw"/>
      <geom name="column" type="cylinder" fromto="0 0 0 0 0 0.2" size="0.035" mass="0.001" material="arm"/>
      <body name="segment1" pos="0 0 0.2">
        <joint name="joint2" class="pitch"/>
        <geom name="joint2" type="cylinder" fromto="0 -0.03 0 0 0.03 0" size="0.03" mass="0.0001" material="joint"/>
        <geom name="segment1" type="capsule" fromto="0 0 0 0 0 0.5" size="0.02" mass="0.001" material="arm"/>
        <body name="segment2" pos="0 0 0.5">
          <joint name="joint3" class="pitch"/>
          <geom name="joint3" type="cylinder" fromto="0 -0.026 0 0 0.026 0" size="0.026" mass="0.0001" material="joint"/>
          <geom name="segment2" type="capsule" fromto="0 0 0 0 0 0.3" size="0.018" mass="0.001" material="arm"/>
          <body name="segment3" pos="0 0 0.3">
            <joint name="joint4" class="pitch"/>
            <geom name="joint4" type="cylinder" fromto="0 -0.022 0 0 0.022 0" size="0.022" mass="0.0001" material="joint"/>
            <geom name="segment3" type="capsule" fromto="0 0 0 0 0 0.2" size="0.016" mass="0.001" material="arm"/>
            <geom name="palm" type="box" size="0.012 0.05 0.006" pos="0 0 0.2" mass="0.0001" material="gripper"/>
            <!-- the hand: tip of the last segment; its x axis points along the segment -->
            <site name="gripper" pos="0 0 0.2" euler="0 -1.5707963267948966 0" size="0.02"/>
            <body name="finger_left" pos="0 0 0.2">
              <joint name="finger_left" class="finger" axis="0 -1 0"/>
              <geom name="finger_left" class="finger" pos="0 -0.006 0.035"/>
            </body>
            <body name="finger_right" pos="0 0 0.2">
              <joint name="finger_right" class="finger" axis="0 1 0"/>
              <geom name="finger_right" class="finger" pos="0 0.006 0.035"/>
            </body>
          </body>
        </body>
      </body>
    </body>

    <!-- stick 1 (long): length 0.6, handle at (-0.8, 0), pointing at 0.75 pi -->
    <body name="stick1" sleep="init" pos="-0.8 0 0.015" euler="0 0 2.356194490192345">
      <freejoint name="stick1"/>
      <inertial pos="0 0 0" mass="0.0001" diaginertia="1e-5 1e-5 1e-5"/>
      <geom name="stick1" type="capsule" fromto="0 0 0 0.6 0 0" size="0.015" material="stick1"/>
      <geom name="handle1" type="sphere" size="0.025" material="handle"/>
      <geom name="magnet1" type="sphere" size="0.025" pos="0.6 0 0" material="magnet"/>
      <site name="handle1" size="0.02"/>
      <site name="magnet1" pos="0.6 0 0" size="0.02"/>
    </body>

    <!-- stick 2 (short): length 0.3, handle at (0.8, 0), pointing at 0.25 pi -->
    <body name="stick2" sleep="init" pos="0.8 0 0.015" euler="0 0 0.7853981633974483">
      <freejoint name="stick2"/>
      <inertial pos="0 0 0" mass="0.0001" diaginertia="1e-5 1e-5 1e-5"/>
      <geom name="stick2" type="capsule" fromto="0 0 0 0.3 0 0" size="0.015" material="stick2"/>
      <geom name="handle2" type="sphere" size="0.025" material="handle"/>
      <geom name="magnet2" type="sphere" size="0.025" pos="0.3 0 0" material="magnet"/>
      <site name="handle2" size="0.02"/>
      <site name="magnet2" pos="0.3 0 0" size="0.02"/>
    </body>

    <!-- the ball (yellow), hanging 1.2 above the shoulder -->
    <body name="ball" sleep="init" pos="0 0 1.4">
      <freejoint name="ball"/>
      <inertial pos="0 0 0" mass="0.0001" diaginertia="1e-5 1e-5 1e-5"/>
      <geom name="ball" type="sphere" size="0.05" material="ball"/>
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
    <general name="joint4" class="arm_servo" joint="joint4"/>
    <general name="gripper" class="finger_servo" joint="finger_left"/>
    <general name="gripper_right" class="finger_servo" joint="finger_right"/>
  </actuator>
</mujoco>
