# G1-class humanoid (29 DoF), whole-body: the project's own primitive-geom model (robots/g1/g1.xml).
# All 29 joints carry position actuators; the policy may drive any of them.
# Torque limits and armature live in the MJCF (armature 0.010 / 0.025 / 0.0072 / 0.0036 / 0.0042
# kg m^2 for the 88 / 139 / 50 / 25 / 5 N m actuator classes).
#
# Contact / constraint budget (plain MuJoCo, pyramidal cones, quiet PD stand on a plane):
#   standing: 8 contacts (4 box corners per foot), 32 rows (pyramidal, condim 3: 4 per contact;
#   24 with elliptic cones), no joint-limit rows;
#   pushed over and lying on the floor: up to 17 contacts / 68 rows (head, torso, thighs, hands),
#   before joint limits (up to 29 more) or any objects in the scene.
# mujoco-warp's bare default njmax (64) is too small for a humanoid; sim.njmax / sim.nconmax
# left unset are sized from the scene (2 contacts per collision geom, 4 rows per contact), which
# covers this with room for falls.
name: g1
mjcf: g1/g1.xml
base_body: pelvis
# Soles hang 0.790 m below the pelvis at the default pose: spawn 2 cm above the ground; the
# pelvis settles at ~0.788 m.
init_pos: [0.0, 0.0, 0.81]
init_quat: [1.0, 0.0, 0.0, 0.0]
default_joint_pos:
  ".*_hip_pitch_joint": -0.15
  ".*_knee_joint": 0.35
  ".*_ankle_pitch_joint": -0.2     # keeps the soles flat: hip + knee + ankle pitch = 0
  # arms relaxed at the sides, elbows bent
  ".*_shoulder_pitch_joint": 0.2
  "left_shoulder_roll_joint": 0.2
  "right_shoulder_roll_joint": -0.2
  ".*_elbow_joint": 0.9
# Gains. The usual G1 locomotion gains (hip/knee 100-150, ankle 40) do not hold this body up
# under PD alone: the sagittal chain ankle-knee-hip-waist has gravity stiffness
# -m g h ~ -235 N m/rad about the ankles (35 kg, CoM 0.69 m above them), more than two kp-40
# ankles give, and it falls within ~1 s. A zero-action PD stand needs stiffer pitch joints
# (hip pitch, knee, ankle pitch); the frontal plane is a closed parallelogram (both feet down)
# and needs lighter roll gains (ankle roll 80 takes a 40 N, 0.2 s side push). kd is capped by explicit-Euler stability of the light
# distal links at dt 0.005 (kp dt^2/I + 2 kd dt/I < 4, I = link + armature): ankle ~0.01,
# wrist ~0.004 kg m^2.
actuators:
  - joints: ".*_hip_pitch_joint"
    kp: 150.0
    kd: 5.0
  - joints: ".*_hip_(roll|yaw)_joint"
    kp: 100.0
    kd: 2.5
  - joints: ".*_knee_joint"
    kp: 300.0
    kd: 6.0
  - joints: ".*_ankle_pitch_joint"
    kp: 300.0
    kd: 2.0
  - joints: ".*_ankle_roll_joint"
    kp: 80.0
    kd: 2.0
  - joints: "waist_.*_joint"
    kp: 150.0
    kd: 4.0
  - joints: ".*_(shoulder_.*|elbow|wrist_.*)_joint"
    kp: 40.0
    kd: 1.0
end_effectors:
  - {name: LF, geom: left_foot, site: left_foot}
  - {name: RF, geom: right_foot, site: right_foot}
  - {name: LH, geom: left_hand, site: left_hand}
  - {name: RH, geom: right_hand, site: right_hand}
