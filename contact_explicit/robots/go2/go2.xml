<!--
  Go2-class quadruped (12 DoF), written for contact_explicit from public figures only
  (see shared notes ROBOTS.md): link lengths, hip placement, masses, joint and torque limits.
  Geometry is primitives only (box trunk, capsule legs, sphere feet): fast in mujoco-warp and
  sufficient for contact-goal tracking, which only cares about the feet.

  Frames: x forward, y left, z up; hip joints sit in the trunk's z = 0 plane.
  Masses are explicit <inertial> per body so the total (15.033 kg) does not depend on geom
  densities; the inertias come from simple shape approximations, not from a CAD model.

  The scene (floor, lights, timestep) is composed by the framework via MjSpec; nothing here
  assumes one. Robot geoms use contype=1 conaffinity=0: they touch a floor that has
  conaffinity=1 but never each other, so self-collision is impossible by construction.

  Velocity limits (not enforced by MuJoCo; for reference / observation scaling):
  hip 30.1, thigh 30.1, calf 15.7 rad/s.
-->
<mujoco model="go2">
  <compiler angle="radian" autolimits="true"/>

  <default>
    <!-- Everything robot-specific lives under class "go2" (childclass of the base), so geoms
         the framework adds to this spec's worldbody (the floor) keep MuJoCo's defaults. -->
    <default class="go2">
      <!-- armature: reflected rotor inertia of a Go2-class actuator. It dominates the light calf's
           own inertia, putting the Kp=30 loop near 45 rad/s, comfortably resolved at dt=0.005. -->
      <joint type="hinge" armature="0.01" damping="0.1" frictionloss="0"/>
      <geom contype="1" conaffinity="0" condim="3" rgba="0.55 0.55 0.58 1"/>
      <site group="4" rgba="1 0 0 1"/>
      <!-- kp/kv: the authors' contact-policy PD (Kp 30, Kd 0.5); forcerange clamps P+D torque. -->
      <position kp="30" kv="0.5" forcelimited="true" ctrllimited="true"/>
      <default class="hip">
        <joint axis="1 0 0" range="-1.0472 1.0472" actuatorfrcrange="-23.7 23.7"/>
        <position ctrlrange="-1.0472 1.0472" forcerange="-23.7 23.7"/>
      </default>
      <default class="thigh">
        <!-- range differs front/rear and is set per joint -->
        <joint axis="0 1 0" actuatorfrcrange="-23.7 23.7"/>
        <geom type="capsule" size="0.02" fromto="0 0 -0.02 0 0 -0.19"/>
        <position forcerange="-23.7 23.7"/>
      </default>
      <default class="calf">
        <joint axis="0 1 0" range="-2.7227 -0.83776" actuatorfrcrange="-45.43 45.43"/>
        <!-- ends 0.023 above the foot centre: even with the shin tilted, it stays clear of the
             ground whenever the foot sphere touches it, so only feet touch in stance -->
        <geom type="capsule" size="0.012" fromto="0 0 -0.01 0 0 -0.19"/>
        <position ctrlrange="-2.7227 -0.83776" forcerange="-45.43 45.43"/>
      </default>
      <!-- Feet keep MuJoCo's default solref/solimp. With pyramidal cones a quiet stand creeps:
           the hip-splay load makes the feet slide outward ~2 cm and the base sink ~1.5 cm over
           10 s (soft-contact regularisation). Elliptic cones with impratio 10-100, or noslip,
           remove it; that is a scene (<option>) choice, so it is not made here. -->
      <default class="foot">
        <geom type="sphere" size="0.022" friction="1 0.005 0.0001" rgba="0.1 0.1 0.1 1"/>
      </default>
      <default class="visual">
        <geom contype="0" conaffinity="0" group="2"/>
      </default>
    </default>
  </default>

  <worldbody>
    <body name="base" pos="0 0 0.35" childclass="go2">
      <!-- trunk mass includes battery and electronics; inertia of a 0.38 x 0.16 x 0.12 m box,
           wider than the collision box because the mass sits out toward the hip motors -->
      <inertial pos="0.021 0 -0.005" mass="6.921" diaginertia="0.0231 0.0916 0.098"/>
      <freejoint name="root"/>
      <geom name="trunk" type="box" size="0.19 0.047 0.057" rgba="0.2 0.2 0.22 1"/>
      <site name="imu" pos="0 0 0" size="0.01"/>

      <!-- FL: front left leg -->
      <body name="FL_hip" pos="0.1934 0.0465 0">
        <inertial pos="-0.005 0.002 0" mass="0.678" diaginertia="0.00072 0.0005 0.0005"/>
        <joint name="FL_hip_joint" class="hip"/>
        <geom class="visual" type="cylinder" size="0.046 0.025" zaxis="1 0 0" rgba="0.25 0.25 0.27 1"/>
        <body name="FL_thigh" pos="0 0.0955 0">
          <inertial pos="-0.0036 -0.016 -0.0327" mass="1.1" diaginertia="0.0040 0.0040 0.0008"/>
          <joint name="FL_thigh_joint" class="thigh" range="-1.5708 3.4907"/>
          <geom class="visual" type="cylinder" size="0.045 0.0225" pos="0 -0.025 0" zaxis="0 1 0" rgba="0.25 0.25 0.27 1"/>
          <geom name="FL_thigh" class="thigh"/>
          <body name="FL_calf" pos="0 0 -0.213">
            <inertial pos="0 0 -0.1235" mass="0.25" diaginertia="0.00119 0.00119 0.00003"/>
            <joint name="FL_calf_joint" class="calf"/>
            <geom name="FL_calf" class="calf"/>
            <geom name="FL_foot" class="foot" pos="0 0 -0.213"/>
            <site name="FL_foot" pos="0 0 -0.213" size="0.005"/>
          </body>
        </body>
      </body>
      <!-- FR: front right leg -->
      <body name="FR_hip" pos="0.1934 -0.0465 0">
        <inertial pos="-0.005 -0.002 0" mass="0.678" diaginertia="0.00072 0.0005 0.0005"/>
        <joint name="FR_hip_joint" class="hip"/>
        <geom class="visual" type="cylinder" size="0.046 0.025" zaxis="1 0 0" rgba="0.25 0.25 0.27 1"/>
        <body name="FR_thigh" pos="0 -0.0955 0">
          <inertial pos="-0.0036 0.016 -0.0327" mass="1.1" diaginertia="0.0040 0.0040 0.0008"/>
          <joint name="FR_thigh_joint" class="thigh" range="-1.5708 3.4907"/>
          <geom class="visual" type="cylinder" size="0.045 0.0225" pos="0 0.025 0" zaxis="0 1 0" rgba="0.25 0.25 0.27 1"/>
          <geom name="FR_thigh" class="thigh"/>
          <body name="FR_calf" pos="0 0 -0.213">
            <inertial pos="0 0 -0.1235" mass="0.25" diaginertia="0.00119 0.00119 0.00003"/>
            <joint name="FR_calf_joint" class="calf"/>
            <geom name="FR_calf" class="calf"/>
            <geom name="FR_foot" class="foot" pos="0 0 -0.213"/>
            <site name="FR_foot" pos="0 0 -0.213" size="0.005"/>
          </body>
        </body>
      </body>
      <!-- RL: rear left leg -->
      <body name="RL_hip" pos="-0.1934 0.0465 0">
        <inertial pos="0.005 0.002 0" mass="0.678" diaginertia="0.00072 0.0005 0.0005"/>
        <joint name="RL_hip_joint" class="hip"/>
        <geom class="visual" type="cylinder" size="0.046 0.025" zaxis="1 0 0" rgba="0.25 0.25 0.27 1"/>
        <body name="RL_thigh" pos="0 0.0955 0">
          <inertial pos="-0.0036 -0.016 -0.0327" mass="1.1" diaginertia="0.0040 0.0040 0.0008"/>
          <joint name="RL_thigh_joint" class="thigh" range="-0.5236 4.5379"/>
          <geom class="visual" type="cylinder" size="0.045 0.0225" pos="0 -0.025 0" zaxis="0 1 0" rgba="0.25 0.25 0.27 1"/>
          <geom name="RL_thigh" class="thigh"/>
          <body name="RL_calf" pos="0 0 -0.213">
            <inertial pos="0 0 -0.1235" mass="0.25" diaginertia="0.00119 0.00119 0.00003"/>
            <joint name="RL_calf_joint" class="calf"/>
            <geom name="RL_calf" class="calf"/>
            <geom name="RL_foot" class="foot" pos="0 0 -0.213"/>
            <site name="RL_foot" pos="0 0 -0.213" size="0.005"/>
          </body>
        </body>
      </body>
      <!-- RR: rear right leg -->
      <body name="RR_hip" pos="-0.1934 -0.0465 0">
        <inertial pos="0.005 -0.002 0" mass="0.678" diaginertia="0.00072 0.0005 0.0005"/>
        <joint name="RR_hip_joint" class="hip"/>
        <geom class="visual" type="cylinder" size="0.046 0.025" zaxis="1 0 0" rgba="0.25 0.25 0.27 1"/>
        <body name="RR_thigh" pos="0 -0.0955 0">
          <inertial pos="-0.0036 0.016 -0.0327" mass="1.1" diaginertia="0.0040 0.0040 0.0008"/>
          <joint name="RR_thigh_joint" class="thigh" range="-0.5236 4.5379"/>
          <geom class="visual" type="cylinder" size="0.045 0.0225" pos="0 0.025 0" zaxis="0 1 0" rgba="0.25 0.25 0.27 1"/>
          <geom name="RR_thigh" class="thigh"/>
          <body name="RR_calf" pos="0 0 -0.213">
            <inertial pos="0 0 -0.1235" mass="0.25" diaginertia="0.00119 0.00119 0.00003"/>
            <joint name="RR_calf_joint" class="calf"/>
            <geom name="RR_calf" class="calf"/>
            <geom name="RR_foot" class="foot" pos="0 0 -0.213"/>
            <site name="RR_foot" pos="0 0 -0.213" size="0.005"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <position name="FL_hip" class="hip" joint="FL_hip_joint"/>
    <position name="FL_thigh" class="thigh" joint="FL_thigh_joint" ctrlrange="-1.5708 3.4907"/>
    <position name="FL_calf" class="calf" joint="FL_calf_joint"/>
    <position name="FR_hip" class="hip" joint="FR_hip_joint"/>
    <position name="FR_thigh" class="thigh" joint="FR_thigh_joint" ctrlrange="-1.5708 3.4907"/>
    <position name="FR_calf" class="calf" joint="FR_calf_joint"/>
    <position name="RL_hip" class="hip" joint="RL_hip_joint"/>
    <position name="RL_thigh" class="thigh" joint="RL_thigh_joint" ctrlrange="-0.5236 4.5379"/>
    <position name="RL_calf" class="calf" joint="RL_calf_joint"/>
    <position name="RR_hip" class="hip" joint="RR_hip_joint"/>
    <position name="RR_thigh" class="thigh" joint="RR_thigh_joint" ctrlrange="-0.5236 4.5379"/>
    <position name="RR_calf" class="calf" joint="RR_calf_joint"/>
  </actuator>
</mujoco>
