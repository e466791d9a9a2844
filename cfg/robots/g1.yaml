# G1-class humanoid (29 DoF), whole-body: the project's own primitive-geom model (robots/g1/g1.xml).
# All 29 joints carry position actuators; the policy may drive any of them.
# Torque limits and armature live in the MJCF (armature 0.010 / 0.025 / 0.0072 / 0.0036 / 0.0042
# kg m^2 for the 88 / 139 / 50 / 25 / 5 N m actuator classes).
#
# Contact / constraint budget (plain MuJoCo, pyramidal cones, quiet PD stand on a plane):
# @BUDGET@
# mujoco-warp's bare default njmax (64) is too small for a humanoid; sim.njmax / sim.nconmax
# left unset are sized from the scene (2 contacts per collision geom, 4 rows per contact), which
# covers this with room for falls.
name: g1
mjcf: g1/g1.xml
base_body: pelvis
# Soles hang @SOLE@ m below the pelvis at the default pose: spawn 2 cm above the ground.
init_pos: [0.0, 0.0, 0.82]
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
actuators:
  - joints: ".*_hip_(pitch|roll|yaw)_joint"
    kp: 100.0
    kd: 2.5
  - joints: ".*_knee_joint"
    kp: 150.0
    kd: 4.0
  - joints: ".*_ankle_(pitch|roll)_joint"
    kp: 200.0
    kd: 2.0
  - joints: "waist_.*_joint"
    kp: 100.0
    kd: 2.5
  - joints: ".*_(shoulder_.*|elbow|wrist_.*)_joint"
    kp: 40.0
    kd: 1.0
end_effectors:
  - {name: LF, geom: left_foot, site: left_foot}
  - {name: RF, geom: right_foot, site: right_foot}
  - {name: LH, geom: left_hand, site: left_hand}
  - {name: RH, geom: right_hand, site: right_hand}
