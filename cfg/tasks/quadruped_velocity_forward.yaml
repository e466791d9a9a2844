# The paper's velocity baseline: trained only on forward/backward speeds (v_y = 0, no turning).
base: quadruped_velocity.yaml
name: Quadruped-Velocity-Forward
description: Velocity baseline of the paper, v_x ~ U(-0.65, 0.65) m/s, v_y = 0, w_z = 0
env:
  commands:
    base_velocity:
      params:
        lin_vel_x: [-0.65, 0.65]
        lin_vel_y: [0.0, 0.0]
        ang_vel_z: [0.0, 0.0]
