<!--
  G1-class humanoid (29 DoF), written for contact_explicit from public figures only (shared
  notes ROBOTS.md): overall height 1.32 m, mass ~35 kg, pelvis standing height ~0.79 m,
  knee-to-ankle 0.30 m, joint ranges and torque limits. No vendor model was copied; link
  offsets, masses and inertias are the project's own estimates (simple shape approximations).

  Frames: x forward, y left, z up; all joint axes as listed in the classes below, the same on
  both sides (roll/yaw ranges are mirrored for the right side). Zero pose: legs straight, arms
  hanging straight down. Sign conventions: hip/ankle pitch < 0 swings the leg/toe forward-up,
  knee > 0 flexes, hip/shoulder roll > 0 moves the left limb outward (the right inward),
  shoulder pitch < 0 raises the arm forward, elbow > 0 flexes (forearm forward-up).
  Joint order (and actuator order): left leg, right leg, waist, left arm, right arm.

  Total mass 34.66 kg in explicit <inertial> elements (geoms carry no mass): pelvis 4.0,
  waist links 0.6, torso with head, battery and computer 9.4, each leg 7.08 (hip links 1.2 +
  1.3, thigh 2.2, shin 1.7, ankle 0.08, foot 0.6), each arm 3.25 (shoulder links 0.65 + 0.6,
  upper arm 0.6, forearm 0.55, wrist links 0.3 + 0.25, hand 0.3).
  Key lengths: pelvis origin to hip pitch axis 0.10, hip pitch to knee 0.35, knee to ankle 0.30,
  ankle to sole 0.05 (straight leg 0.80; 0.79 at the default pose); shoulder 0.34 above the
  pelvis, shoulder to elbow 0.20, elbow to wrist 0.18, wrist to hand centre 0.06; head top 1.32.
  Collision geoms are primitives only (15): pelvis/torso boxes, head sphere, capsule thighs,
  shins, upper arms and forearms, box feet, sphere ("rubber ball") hands.

  The scene (floor, objects, lights, timestep) is composed by the framework via MjSpec; nothing
  here assumes one. Robot geoms use contype=1 conaffinity=0: they touch a floor or object that
  has conaffinity=1 but never each other, so self-collision is impossible by construction.

  Velocity limits (not enforced by MuJoCo; for reference / observation scaling):
  hip pitch/yaw 32, hip roll 20, knee 20, ankle 37, arm (shoulder, elbow, wrist roll) 37,
  wrist pitch/yaw 22 rad/s.
-->
<mujoco model="g1">
  <compiler angle="radian" autolimits="true"/>

  <default>
    <!-- Everything robot-specific lives under class "g1" (childclass of the pelvis), so geoms the
         framework adds to this spec's worldbody (floor, table, objects) keep MuJoCo's defaults. -->
    <default class="g1">
      <joint type="hinge" damping="0.1" frictionloss="0"/>
      <geom contype="1" conaffinity="0" condim="3" rgba="0.55 0.55 0.58 1"/>
      <site group="4" rgba="1 0 0 1"/>
      <!-- ctrlrange is inherited from the joint range; forcerange = torque limit per class.
           kp/kv here are the whole-body defaults of cfg/robots/g1.yaml (the framework rewrites
           them from the robot YAML). -->
      <position forcelimited="true" ctrllimited="true" inheritrange="1"/>

      <!-- armature: reflected rotor inertia, the project's estimate per actuator class:
           88 N m 0.010, 139 N m 0.025, 50 N m 0.0072, 25 N m 0.0036, 5 N m (wrist) 0.0042 kg m^2 -->
      <default class="hip_pitch">
        <joint axis="0 1 0" range="-2.53 2.88" actuatorfrcrange="-88 88" armature="0.010"/>
        <position kp="150" kv="5" forcerange="-88 88"/>
      </default>
      <default class="hip_roll">
        <!-- range is side-dependent: set per joint (left -0.52..2.97, right -2.97..0.52) -->
        <joint axis="1 0 0" actuatorfrcrange="-139 139" armature="0.025"/>
        <position kp="100" kv="2.5" forcerange="-139 139"/>
      </default>
      <default class="hip_yaw">
        <joint axis="0 0 1" range="-2.76 2.76" actuatorfrcrange="-88 88" armature="0.010"/>
        <position kp="100" kv="2.5" forcerange="-88 88"/>
      </default>
      <default class="knee">
        <joint axis="0 1 0" range="-0.087 2.88" actuatorfrcrange="-139 139" armature="0.025"/>
        <position kp="300" kv="6" forcerange="-139 139"/>
      </default>
      <default class="ankle_pitch">
        <joint axis="0 1 0" range="-0.87 0.52" actuatorfrcrange="-50 50" armature="0.0072"/>
        <position kp="300" kv="2" forcerange="-50 50"/>
      </default>
      <default class="ankle_roll">
        <joint axis="1 0 0" range="-0.26 0.26" actuatorfrcrange="-50 50" armature="0.0072"/>
        <position kp="80" kv="2" forcerange="-50 50"/>
      </default>
      <default class="waist_yaw">
        <joint axis="0 0 1" range="-2.618 2.618" actuatorfrcrange="-88 88" armature="0.010"/>
        <position kp="150" kv="4" forcerange="-88 88"/>
      </default>
      <default class="waist_roll">
        <joint axis="1 0 0" range="-0.52 0.52" actuatorfrcrange="-50 50" armature="0.0072"/>
        <position kp="150" kv="4" forcerange="-50 50"/>
      </default>
      <default class="waist_pitch">
        <joint axis="0 1 0" range="-0.52 0.52" actuatorfrcrange="-50 50" armature="0.0072"/>
        <position kp="150" kv="4" forcerange="-50 50"/>
      </default>
      <!-- arm ranges other than wrist pitch/yaw are not in the notes: estimates -->
      <default class="shoulder_pitch">
        <joint axis="0 1 0" range="-3.09 2.67" actuatorfrcrange="-25 25" armature="0.0036"/>
        <position kp="40" kv="1" forcerange="-25 25"/>
      </default>
      <default class="shoulder_roll">
        <!-- range is side-dependent: set per joint (left -1.59..2.25, right -2.25..1.59) -->
        <joint axis="1 0 0" actuatorfrcrange="-25 25" armature="0.0036"/>
        <position kp="40" kv="1" forcerange="-25 25"/>
      </default>
      <default class="shoulder_yaw">
        <joint axis="0 0 1" range="-2.62 2.62" actuatorfrcrange="-25 25" armature="0.0036"/>
        <position kp="40" kv="1" forcerange="-25 25"/>
      </default>
      <default class="elbow">
        <joint axis="0 -1 0" range="-1.05 2.09" actuatorfrcrange="-25 25" armature="0.0036"/>
        <position kp="40" kv="1" forcerange="-25 25"/>
      </default>
      <default class="wrist_roll">
        <!-- about the forearm's long axis -->
        <joint axis="0 0 1" range="-1.97 1.97" actuatorfrcrange="-25 25" armature="0.0036"/>
        <position kp="40" kv="1" forcerange="-25 25"/>
      </default>
      <default class="wrist_pitch">
        <joint axis="0 1 0" range="-1.614 1.614" actuatorfrcrange="-5 5" armature="0.0042"/>
        <position kp="40" kv="1" forcerange="-5 5"/>
      </default>
      <default class="wrist_yaw">
        <joint axis="1 0 0" range="-1.614 1.614" actuatorfrcrange="-5 5" armature="0.0042"/>
        <position kp="40" kv="1" forcerange="-5 5"/>
      </default>

      <!-- collision geoms -->
      <default class="thigh">
        <geom type="capsule" size="0.05" fromto="0 0 0 0 0 -0.19"/>
      </default>
      <default class="shin">
        <!-- ends 0.06 above the ankle axis: clear of the ground whenever the sole is on it -->
        <geom type="capsule" size="0.04" fromto="0 0 -0.04 0 0 -0.24"/>
      </default>
      <default class="foot">
        <!-- sole 0.05 below the ankle axes; 0.20 x 0.08 m, ankle 0.065 from the heel -->
        <geom type="box" size="0.10 0.04 0.025" pos="0.035 0 -0.025" friction="1 0.005 0.0001"
              rgba="0.1 0.1 0.1 1"/>
      </default>
      <default class="upper_arm">
        <geom type="capsule" size="0.03" fromto="0 0 0.05 0 0 -0.11"/>
      </default>
      <default class="forearm">
        <geom type="capsule" size="0.025" fromto="0 0 -0.02 0 0 -0.16"/>
      </default>
      <default class="hand">
        <geom type="sphere" size="0.035" rgba="0.1 0.1 0.1 1"/>
      </default>
    </default>
  </default>

  <worldbody>
    <body name="pelvis" pos="0 0 0.80" childclass="g1">
      <!-- pelvis: hip motors' housings, no battery; inertia of a 0.16 x 0.24 x 0.14 m box -->
      <inertial pos="0 0 -0.03" mass="4" diaginertia="0.02573 0.01507 0.02773"/>
      <freejoint name="root"/>
      <geom name="pelvis" type="box" size="0.06 0.09 0.05" pos="0 0 -0.03" rgba="0.2 0.2 0.22 1"/>
      <site name="imu" pos="0 0 0" size="0.01"/>

      <!-- left leg: hip pitch -> roll -> yaw, knee, ankle pitch -> roll (serial model of the ankle) -->
      <body name="left_hip_pitch_link" pos="0 0.065 -0.10">
        <inertial pos="0 0.015 -0.02" mass="1.2" diaginertia="0.00139 0.0015 0.00139"/>
        <joint name="left_hip_pitch_joint" class="hip_pitch"/>
        <body name="left_hip_roll_link" pos="0 0.035 -0.04">
          <inertial pos="0 0 -0.03" mass="1.3" diaginertia="0.001966 0.001676 0.001676"/>
          <joint name="left_hip_roll_joint" class="hip_roll" range="-0.52 2.97"/>
          <body name="left_hip_yaw_link" pos="0 0 -0.07">
            <inertial pos="0 0 -0.1" mass="2.2" diaginertia="0.01194 0.01194 0.00275"/>
            <joint name="left_hip_yaw_joint" class="hip_yaw"/>
            <geom name="left_thigh" class="thigh"/>
            <body name="left_knee_link" pos="0 0 -0.24">
              <inertial pos="0 0 -0.11" mass="1.7" diaginertia="0.01026 0.01026 0.00136"/>
              <joint name="left_knee_joint" class="knee"/>
              <geom name="left_shin" class="shin"/>
              <body name="left_ankle_pitch_link" pos="0 0 -0.30">
                <inertial pos="0 0 0" mass="0.08" diaginertia="1.87e-05 1.60e-05 1.87e-05"/>
                <joint name="left_ankle_pitch_joint" class="ankle_pitch"/>
                <body name="left_ankle_roll_link">
                  <inertial pos="0.03 0 -0.03" mass="0.6" diaginertia="4.00e-04 0.00208 0.00232"/>
                  <joint name="left_ankle_roll_joint" class="ankle_roll"/>
                  <geom name="left_foot" class="foot"/>
                  <site name="left_foot" pos="0.035 0 -0.05" size="0.01"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
      <!-- right leg: hip pitch -> roll -> yaw, knee, ankle pitch -> roll (serial model of the ankle) -->
      <body name="right_hip_pitch_link" pos="0 -0.065 -0.10">
        <inertial pos="0 -0.015 -0.02" mass="1.2" diaginertia="0.00139 0.0015 0.00139"/>
        <joint name="right_hip_pitch_joint" class="hip_pitch"/>
        <body name="right_hip_roll_link" pos="0 -0.035 -0.04">
          <inertial pos="0 0 -0.03" mass="1.3" diaginertia="0.001966 0.001676 0.001676"/>
          <joint name="right_hip_roll_joint" class="hip_roll" range="-2.97 0.52"/>
          <body name="right_hip_yaw_link" pos="0 0 -0.07">
            <inertial pos="0 0 -0.1" mass="2.2" diaginertia="0.01194 0.01194 0.00275"/>
            <joint name="right_hip_yaw_joint" class="hip_yaw"/>
            <geom name="right_thigh" class="thigh"/>
            <body name="right_knee_link" pos="0 0 -0.24">
              <inertial pos="0 0 -0.11" mass="1.7" diaginertia="0.01026 0.01026 0.00136"/>
              <joint name="right_knee_joint" class="knee"/>
              <geom name="right_shin" class="shin"/>
              <body name="right_ankle_pitch_link" pos="0 0 -0.30">
                <inertial pos="0 0 0" mass="0.08" diaginertia="1.87e-05 1.60e-05 1.87e-05"/>
                <joint name="right_ankle_pitch_joint" class="ankle_pitch"/>
                <body name="right_ankle_roll_link">
                  <inertial pos="0.03 0 -0.03" mass="0.6" diaginertia="4.00e-04 0.00208 0.00232"/>
                  <joint name="right_ankle_roll_joint" class="ankle_roll"/>
                  <geom name="right_foot" class="foot"/>
                  <site name="right_foot" pos="0.035 0 -0.05" size="0.01"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>

      <!-- waist: yaw -> roll -> pitch, then the torso (chest, battery, computer, head) -->
      <body name="waist_yaw_link" pos="0 0 0.04">
        <inertial pos="0 0 0.01" mass="0.25" diaginertia="1.19e-04 1.19e-04 2.00e-04"/>
        <joint name="waist_yaw_joint" class="waist_yaw"/>
        <body name="waist_roll_link" pos="0 0 0.02">
          <inertial pos="0 0 0" mass="0.35" diaginertia="2.14e-04 2.12e-04 2.12e-04"/>
          <joint name="waist_roll_joint" class="waist_roll"/>
          <body name="torso_link">
            <!-- mass sits high (battery, computer, shoulder motors, head): CoM 0.17 above the
                 waist pitch axis; inertia of a 0.16 x 0.24 x 0.42 m box -->
            <inertial pos="0 0 0.17" mass="9.4" diaginertia="0.1833 0.1582 0.06517"/>
            <joint name="waist_pitch_joint" class="waist_pitch"/>
            <geom name="torso" type="box" size="0.07 0.10 0.15" pos="0 0 0.16" rgba="0.2 0.2 0.22 1"/>
            <geom name="head" type="sphere" size="0.08" pos="0 0 0.40" rgba="0.15 0.15 0.17 1"/>
            <site name="torso" pos="0 0 0.16" size="0.01"/>

        <!-- left arm: shoulder pitch -> roll -> yaw, elbow, wrist roll -> pitch -> yaw, ball hand -->
        <body name="left_shoulder_pitch_link" pos="0 0.1 0.28">
          <inertial pos="0 0.02 0" mass="0.65" diaginertia="4.55e-04 5.20e-04 4.55e-04"/>
          <joint name="left_shoulder_pitch_joint" class="shoulder_pitch"/>
          <body name="left_shoulder_roll_link" pos="0 0.04 0">
            <inertial pos="0 0 -0.04" mass="0.6" diaginertia="5.04e-04 5.04e-04 3.68e-04"/>
            <joint name="left_shoulder_roll_joint" class="shoulder_roll" range="-1.59 2.25"/>
            <body name="left_shoulder_yaw_link" pos="0 0 -0.08">
              <inertial pos="0 0 -0.06" mass="0.6" diaginertia="8.55e-04 8.55e-04 2.70e-04"/>
              <joint name="left_shoulder_yaw_joint" class="shoulder_yaw"/>
              <geom name="left_upper_arm" class="upper_arm"/>
              <body name="left_elbow_link" pos="0 0 -0.12">
                <inertial pos="0 0 -0.06" mass="0.55" diaginertia="7.68e-04 7.68e-04 2.16e-04"/>
                <joint name="left_elbow_joint" class="elbow"/>
                <geom name="left_forearm" class="forearm"/>
                <body name="left_wrist_roll_link" pos="0 0 -0.10">
                  <inertial pos="0 0 -0.04" mass="0.3" diaginertia="2.07e-04 2.07e-04 9.38e-05"/>
                  <joint name="left_wrist_roll_joint" class="wrist_roll"/>
                  <body name="left_wrist_pitch_link" pos="0 0 -0.08">
                    <inertial pos="0 0 0" mass="0.25" diaginertia="6.36e-05 6.05e-05 6.36e-05"/>
                    <joint name="left_wrist_pitch_joint" class="wrist_pitch"/>
                    <body name="left_wrist_yaw_link">
                      <inertial pos="0 0 -0.055" mass="0.3" diaginertia="4.47e-04 4.47e-04 1.47e-04"/>
                      <joint name="left_wrist_yaw_joint" class="wrist_yaw"/>
                      <geom name="left_hand" class="hand" pos="0 0 -0.06"/>
                      <site name="left_hand" pos="0 0 -0.06" size="0.01"/>
                    </body>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
        <!-- right arm: shoulder pitch -> roll -> yaw, elbow, wrist roll -> pitch -> yaw, ball hand -->
        <body name="right_shoulder_pitch_link" pos="0 -0.1 0.28">
          <inertial pos="0 -0.02 0" mass="0.65" diaginertia="4.55e-04 5.20e-04 4.55e-04"/>
          <joint name="right_shoulder_pitch_joint" class="shoulder_pitch"/>
          <body name="right_shoulder_roll_link" pos="0 -0.04 0">
            <inertial pos="0 0 -0.04" mass="0.6" diaginertia="5.04e-04 5.04e-04 3.68e-04"/>
            <joint name="right_shoulder_roll_joint" class="shoulder_roll" range="-2.25 1.59"/>
            <body name="right_shoulder_yaw_link" pos="0 0 -0.08">
              <inertial pos="0 0 -0.06" mass="0.6" diaginertia="8.55e-04 8.55e-04 2.70e-04"/>
              <joint name="right_shoulder_yaw_joint" class="shoulder_yaw"/>
              <geom name="right_upper_arm" class="upper_arm"/>
              <body name="right_elbow_link" pos="0 0 -0.12">
                <inertial pos="0 0 -0.06" mass="0.55" diaginertia="7.68e-04 7.68e-04 2.16e-04"/>
                <joint name="right_elbow_joint" class="elbow"/>
                <geom name="right_forearm" class="forearm"/>
                <body name="right_wrist_roll_link" pos="0 0 -0.10">
                  <inertial pos="0 0 -0.04" mass="0.3" diaginertia="2.07e-04 2.07e-04 9.38e-05"/>
                  <joint name="right_wrist_roll_joint" class="wrist_roll"/>
                  <body name="right_wrist_pitch_link" pos="0 0 -0.08">
                    <inertial pos="0 0 0" mass="0.25" diaginertia="6.36e-05 6.05e-05 6.36e-05"/>
                    <joint name="right_wrist_pitch_joint" class="wrist_pitch"/>
                    <body name="right_wrist_yaw_link">
                      <inertial pos="0 0 -0.055" mass="0.3" diaginertia="4.47e-04 4.47e-04 1.47e-04"/>
                      <joint name="right_wrist_yaw_joint" class="wrist_yaw"/>
                      <geom name="right_hand" class="hand" pos="0 0 -0.06"/>
                      <site name="right_hand" pos="0 0 -0.06" size="0.01"/>
                    </body>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <!-- ctrlrange = joint range (inheritrange); forcerange = torque limit (per class) -->
    <position name="left_hip_pitch" class="hip_pitch" joint="left_hip_pitch_joint"/>
    <position name="left_hip_roll" class="hip_roll" joint="left_hip_roll_joint"/>
    <position name="left_hip_yaw" class="hip_yaw" joint="left_hip_yaw_joint"/>
    <position name="left_knee" class="knee" joint="left_knee_joint"/>
    <position name="left_ankle_pitch" class="ankle_pitch" joint="left_ankle_pitch_joint"/>
    <position name="left_ankle_roll" class="ankle_roll" joint="left_ankle_roll_joint"/>
    <position name="right_hip_pitch" class="hip_pitch" joint="right_hip_pitch_joint"/>
    <position name="right_hip_roll" class="hip_roll" joint="right_hip_roll_joint"/>
    <position name="right_hip_yaw" class="hip_yaw" joint="right_hip_yaw_joint"/>
    <position name="right_knee" class="knee" joint="right_knee_joint"/>
    <position name="right_ankle_pitch" class="ankle_pitch" joint="right_ankle_pitch_joint"/>
    <position name="right_ankle_roll" class="ankle_roll" joint="right_ankle_roll_joint"/>
    <position name="waist_yaw" class="waist_yaw" joint="waist_yaw_joint"/>
    <position name="waist_roll" class="waist_roll" joint="waist_roll_joint"/>
    <position name="waist_pitch" class="waist_pitch" joint="waist_pitch_joint"/>
    <position name="left_shoulder_pitch" class="shoulder_pitch" joint="left_shoulder_pitch_joint"/>
    <position name="left_shoulder_roll" class="shoulder_roll" joint="left_shoulder_roll_joint"/>
    <position name="left_shoulder_yaw" class="shoulder_yaw" joint="left_shoulder_yaw_joint"/>
    <position name="left_elbow" class="elbow" joint="left_elbow_joint"/>
    <position name="left_wrist_roll" class="wrist_roll" joint="left_wrist_roll_joint"/>
    <position name="left_wrist_pitch" class="wrist_pitch" joint="left_wrist_pitch_joint"/>
    <position name="left_wrist_yaw" class="wrist_yaw" joint="left_wrist_yaw_joint"/>
    <position name="right_shoulder_pitch" class="shoulder_pitch" joint="right_shoulder_pitch_joint"/>
    <position name="right_shoulder_roll" class="shoulder_roll" joint="right_shoulder_roll_joint"/>
    <position name="right_shoulder_yaw" class="shoulder_yaw" joint="right_shoulder_yaw_joint"/>
    <position name="right_elbow" class="elbow" joint="right_elbow_joint"/>
    <position name="right_wrist_roll" class="wrist_roll" joint="right_wrist_roll_joint"/>
    <position name="right_wrist_pitch" class="wrist_pitch" joint="right_wrist_pitch_joint"/>
    <position name="right_wrist_yaw" class="wrist_yaw" joint="right_wrist_yaw_joint"/>
  </actuator>
</mujoco>
