# Velocity-command locomotion for the Go2-class quadruped: track (v_x, v_y, w_z) in the base frame.
name: Quadruped-Velocity
description: Go2-class quadruped tracks planar velocity and yaw-rate commands on flat ground
seed: 42

env:
  num_envs: 4096
  episode_length_s: 20.0
  log_interval: 24                    # = agent.num_steps_per_env: one report per iteration
  scene:
    robot: go2
    terrain: {type: plane, friction: [1.0, 0.005, 0.0001]}
    contact_sensors:
      base: {bodies: base}                        # trunk on the ground ends the episode
      legs: {geoms: ".*_(thigh|calf)"}            # thigh and shin geoms (not the feet) should not touch
  sim:
    dt: 0.005
    decimation: 4
    iterations: 10
    ls_iterations: 20

  actions:
    joint_pos:
      func: JointPositionAction
      params: {joints: ".*", scale: 0.25, use_default_offset: true}

  commands:
    base_velocity:
      func: UniformVelocityCommand
      resampling_time_range: [10.0, 10.0]
      params:
        lin_vel_x: [-1.0, 1.0]
        lin_vel_y: [-0.5, 0.5]
        ang_vel_z: [-1.0, 1.0]
        rel_standing_envs: 0.02

  observations:
    policy:
      enable_corruption: true
      terms:
        base_lin_vel: {func: base_lin_vel, noise: {type: uniform, low: -0.1, high: 0.1}}
        base_ang_vel: {func: base_ang_vel, scale: 0.25, noise: {type: uniform, low: -0.2, high: 0.2}}
        projected_gravity: {func: projected_gravity, noise: {type: uniform, low: -0.05, high: 0.05}}
        velocity_commands: {func: generated_commands, params: {command_name: base_velocity}}
        joint_pos: {func: joint_pos_rel, noise: {type: uniform, low: -0.01, high: 0.01}}
        joint_vel: {func: joint_vel, scale: 0.05, noise: {type: uniform, low: -1.5, high: 1.5}}
        actions: {func: last_action}
    critic:
      terms:
        base_lin_vel: {func: base_lin_vel}
        base_ang_vel: {func: base_ang_vel, scale: 0.25}
        projected_gravity: {func: projected_gravity}
        velocity_commands: {func: generated_commands, params: {command_name: base_velocity}}
        joint_pos: {func: joint_pos_rel}
        joint_vel: {func: joint_vel, scale: 0.05}
        actions: {func: last_action}
        base_height: {func: base_height}
        feet_contact: {func: ee_contact}
        feet_friction: {func: ee_friction}

  rewards:
    track_lin_vel_xy: {func: track_lin_vel_xy_exp, weight: 1.5, params: {command_name: base_velocity, std: 0.5}}
    track_ang_vel_z: {func: track_ang_vel_z_exp, weight: 0.75, params: {command_name: base_velocity, std: 0.5}}
    lin_vel_z: {func: lin_vel_z_l2, weight: -2.0}
    ang_vel_xy: {func: ang_vel_xy_l2, weight: -0.05}
    flat_orientation: {func: flat_orientation_l2, weight: -1.0}
    joint_torques: {func: joint_torques_l2, weight: -1.0e-4}
    joint_acc: {func: joint_acc_l2, weight: -2.5e-7}
    action_rate: {func: action_rate_l2, weight: -0.01}
    joint_limits: {func: joint_pos_limits, weight: -10.0}
    feet_air_time: {func: FeetAirTime, weight: 0.25, params: {command_name: base_velocity, threshold: 0.4}}
    leg_contacts: {func: undesired_contacts, weight: -1.0, params: {sensor: legs}}
    # Without it, early episodes whose penalties outweigh tracking teach the policy to fall
    # on purpose (seen on the first GPU run: episodes shrank to ~0.4 s).
    termination: {func: is_terminated, weight: -200.0}

  terminations:
    time_out: {func: time_out, time_out: true}
    base_contact: {func: illegal_contact, params: {sensor: base}}
    bad_orientation: {func: bad_orientation, params: {limit_angle: 1.2}}

  events:
    feet_friction: {func: randomize_friction, mode: startup, params: {friction_range: [0.4, 1.25], geoms: ".*_foot"}}
    base_mass: {func: randomize_body_mass, mode: startup,
                params: {bodies: base, mass_add_range: [-1.0, 2.0], com_range: [-0.02, 0.02]}}
    motor_strength: {func: randomize_actuator_gains, mode: startup,
                     params: {kp_scale_range: [0.9, 1.1], kd_scale_range: [0.9, 1.1]}}
    reset_base: {func: reset_root_state_uniform, mode: reset,
                 params: {pose_range: {yaw: [-3.14159, 3.14159]},
                          velocity_range: {x: [-0.5, 0.5], y: [-0.5, 0.5], yaw: [-0.5, 0.5]}}}
    reset_joints: {func: reset_joints_by_scale, mode: reset, params: {position_range: [0.5, 1.5], velocity_range: [0.0, 0.0]}}
    push: {func: push_by_setting_velocity, mode: interval, interval_range_s: [10.0, 15.0],
           params: {velocity_range: {x: [-0.5, 0.5], y: [-0.5, 0.5]}}}

agent:
  num_steps_per_env: 24
  max_iterations: 1500
  save_interval: 100
  obs_groups: {actor: [policy], critic: [critic]}
  algorithm:
    learning_rate: 1.0e-3
    schedule: adaptive
    desired_kl: 0.01
    num_learning_epochs: 3   # 447 k steps/s on an H100 against 342 k with 5; meets the tracking targets (docs/results.md)
    num_mini_batches: 4
    clip_param: 0.2
    gamma: 0.99
    lam: 0.95
    value_loss_coef: 1.0
    use_clipped_value_loss: true
    entropy_coef: 0.01
    entropy_coef_final: 0.001
    entropy_decay_updates: 1000
    max_grad_norm: 1.0
  actor:
    class_name: RNNModel
    rnn_type: gru
    rnn_hidden_dim: 256
    rnn_num_layers: 1
    hidden_dims: [256, 128]
    activation: elu
    obs_normalization: true
    distribution_cfg: {class_name: GaussianDistribution, init_std: 1.0, std_type: scalar}
  critic:
    class_name: RNNModel
    rnn_type: gru
    rnn_hidden_dim: 256
    rnn_num_layers: 1
    hidden_dims: [256, 128]
    activation: elu
    obs_normalization: true
