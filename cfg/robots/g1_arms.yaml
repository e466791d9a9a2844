# G1-class humanoid for bimanual manipulation: same MJCF as g1.yaml (robots/g1/g1.xml), with
# the authors' bimanual gains. Legs and waist are held at the default pose by stiff fixed PD;
# the 14 arm joints have gains from the rotor armature, kp = armature * omega^2 and
# kd = 2 * armature * omega (damping ratio 1) with omega = 2 pi 10 rad/s (omega^2 = 3947.84).
# The task chooses which joints the policy drives (here: the arm joints).
#
# Armature per arm group (the project's estimates, also in the MJCF; restated here so the gains
# and the armature they come from stay together):
#   shoulder pitch/roll/yaw, elbow, wrist roll (25 N m class): 0.0036 kg m^2 -> kp 14.21, kd 0.452
#   wrist pitch/yaw (5 N m class, higher reduction):          0.0042 kg m^2 -> kp 16.58, kd 0.528
# These soft arm gains do not hold the arms against gravity without the policy: under PD alone
# the arms sag by 0.14 rad at the shoulder and the elbows open 0.10 rad
# (hands drop ~7 cm, to ~0.79 m).
#
# Contact / constraint budget: as g1.yaml (standing 8 contacts / 32 rows; over 64 rows once fallen);
# the box and the table add their own.
name: g1_arms
mjcf: g1/g1.xml
base_body: pelvis
# The stand's kd (below) is stable only with the actuators' velocity terms integrated implicitly.
integrator: implicitfast
# Spawn at the height the stand settles to (soles 0.790 m below the pelvis, 2 mm of PD sag):
# from 0.81 (g1.yaml) the body falls 2 cm onto its feet in the first 0.08 s of every episode,
# which moves the hands off where a reset event or a scripted IK put them.
init_pos: [0.0, 0.0, 0.792]
init_quat: [1.0, 0.0, 0.0, 0.0]
default_joint_pos:
  ".*_hip_pitch_joint": -0.15
  ".*_knee_joint": 0.35
  ".*_ankle_pitch_joint": -0.2
  # arms held in front for manipulation: hand centres 0.28 m ahead of the pelvis at
  # 0.85 m height, 0.28 m apart (r 0.035 spheres: a 0.2 m box fits between them)
  ".*_shoulder_pitch_joint": -0.3
  ".*_elbow_joint": 0.9
actuators:
  # legs and waist: stiff, damped fixed PD holding the default pose. A stand at g1.yaml's gains
  # (kp 300-400, kd 2-8, the kd that explicit Euler allows the light ankle) rocks on its ankles
  # whenever the arms move: damping ratio ~0.015, the pelvis swings 3 cm and pitches 0.065 rad,
  # the hands 5 cm, for seconds (benchmarks/stand_sway.py). Twice the stiffness and 20 times the
  # damping keep the pelvis within 1 cm. Such kd is stable only with the actuators' velocity
  # terms integrated implicitly (integrator below).
  - joints: ".*_hip_(pitch|roll|yaw)_joint"
    kp: 600.0
    kd: 120.0
  - joints: ".*_knee_joint"
    kp: 800.0
    kd: 160.0
  - joints: ".*_ankle_pitch_joint"
    kp: 800.0
    kd: 40.0
  - joints: ".*_ankle_roll_joint"
    kp: 300.0
    kd: 40.0
  - joints: "waist_.*_joint"
    kp: 600.0
    kd: 120.0
  # arms: armature * omega^2, 2 * armature * omega
  - joints: ".*_(shoulder_(pitch|roll|yaw)|elbow|wrist_roll)_joint"
    kp: 14.212
    kd: 0.4524
    armature: 0.0036
  - joints: ".*_wrist_(pitch|yaw)_joint"
    kp: 16.581
    kd: 0.5278
    armature: 0.0042
end_effectors:
  - {name: LH, geom: left_hand, site: left_hand}
  - {name: RH, geom: right_hand, site: right_hand}
