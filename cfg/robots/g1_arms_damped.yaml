# g1_arms with the arms critically damped on their own inertia. g1_arms takes kd = 2 * armature *
# omega, damping ratio 1 for the rotor alone; with the links the arm carries, its shoulders ring at
# a damping ratio of 0.15 and its elbow at 0.31 (joint-space inertia M_ii at the default pose:
# shoulder pitch 0.156, roll 0.135, yaw 0.025, elbow 0.038, wrists 0.004-0.006 kg m^2). Here
# kd = 2 sqrt(kp M_ii), kp unchanged, so a target step settles without overshoot; the wrists, whose
# rotor dominates, keep g1_arms' kd. Under training's action noise a box held between the hands
# swings less (benchmarks/held_lift.py --hold --noise 0.23; docs/results.md, thirty-eighth session).
base: g1_arms.yaml
name: g1_arms_damped
actuators:
  # arms: kp = armature * omega^2 as g1_arms, kd = 2 sqrt(kp M_ii). Listed before g1_arms' groups,
  # so that they, not g1_arms' arm groups, take the arm joints (the first matching group wins).
  - joints: ".*_shoulder_(pitch|roll)_joint"
    kp: 14.212
    kd: 2.9
    armature: 0.0036
  - joints: ".*_shoulder_yaw_joint"
    kp: 14.212
    kd: 1.2
    armature: 0.0036
  - joints: ".*_elbow_joint"
    kp: 14.212
    kd: 1.5
    armature: 0.0036
  - joints: ".*_wrist_roll_joint"
    kp: 14.212
    kd: 0.4524
    armature: 0.0036
  - joints: ".*_wrist_(pitch|yaw)_joint"
    kp: 16.581
    kd: 0.5278
    armature: 0.0042
  # legs and waist: g1_arms' groups (its arm groups, shadowed by the ones above, match no joint)
  - copy_of: g1_arms.yaml#actuators
