# Go2-class quadruped (12 DoF): the project's own primitive-geom model (robots/go2/go2.xml).
# Torque limits (23.7 / 23.7 / 45.43 N m) and armature (0.01) live in the MJCF.
name: go2
mjcf: go2/go2.xml
base_body: base
# Feet hang ~0.322 m below the base at the default pose: spawn ~3 cm above the ground and
# let it drop; it settles at ~0.28 m under Kp 30.
init_pos: [0.0, 0.0, 0.35]
init_quat: [1.0, 0.0, 0.0, 0.0]
default_joint_pos:
  ".*L_hip_joint": 0.1      # hips splay outward on both sides
  ".*R_hip_joint": -0.1
  "F[LR]_thigh_joint": 0.8
  "R[LR]_thigh_joint": 1.0
  ".*_calf_joint": -1.5
actuators:
  # The authors' contact-policy PD setting.
  - joints: ".*"
    kp: 30.0
    kd: 0.5
end_effectors:
  - {name: FL, geom: FL_foot, site: FL_foot}
  - {name: FR, geom: FR_foot, site: FR_foot}
  - {name: RL, geom: RL_foot, site: RL_foot}
  - {name: RR, geom: RR_foot, site: RR_foot}
