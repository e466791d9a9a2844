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
# the arms sag by @SAG@ rad at the shoulder (hands drop ~@DROP@ m).
#
# Contact / constraint budget: see g1.yaml (same robot; the box and table add their own contacts).
name: g1_arms
mjcf: g1/g1.xml
base_body: pelvis
init_pos: [0.0, 0.0, 0.82]
init_quat: [1.0, 0.0, 0.0, 0.0]
default_joint_pos:
  ".*_hip_pitch_joint": -0.15
  ".*_knee_joint": 0.35
  ".*_ankle_pitch_joint": -0.2
  # arms held in front for manipulation: hands ~@HANDX@ m ahead of the pelvis at ~@HANDZ@ m height,
  # @HANDY@ m apart (a 0.2 m box fits between them)
  ".*_shoulder_pitch_joint": -0.3
  ".*_elbow_joint": 0.9
actuators:
  # legs and waist: stiff fixed PD holding the default pose
  - joints: ".*_hip_(pitch|roll|yaw)_joint"
    kp: 200.0
    kd: 5.0
  - joints: ".*_knee_joint"
    kp: 250.0
    kd: 6.0
  - joints: ".*_ankle_(pitch|roll)_joint"
    kp: 80.0
    kd: 3.0
  - joints: "waist_.*_joint"
    kp: 200.0
    kd: 5.0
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
