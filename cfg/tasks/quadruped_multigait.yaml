# The paper's multi-gait quadruped: one policy realises contact plans of five gaits.
name: Quadruped-MultiGait
description: Go2-class quadruped tracks contact goals of trot, pace, bound, jump and crawl plans
seed: 42

env:
  num_envs: 8192
  episode_length_s: 15.0
  log_interval: 24
  scene:
    robot: go2
    terrain: {type: plane, friction: [1.0, 0.005, 0.0001]}
    contact_sensors:
      base: {bodies: base}
      legs: {geoms: ".*_(thigh|calf)"}   # thigh and shin geoms, not the feet
  sim: {dt: 0.005, decimation: 4, iterations: 10, ls_iterations: 20}

  actions:
    joint_pos:
      func: JointPositionAction
      # The authors' setting: default + 0.35 a, EMA filter 0.5.
      params: {joints: ".*", scale: 0.35, use_default_offset: true, ema_alpha: 0.5}

  commands:
    contact_goal:
      func: ContactGoalCommand
      resampling_time_range: [5.0, 5.0]      # only used when switch_gait is true
      params:
        gaits: [trot, pace, bound, jump, crawl]
        command_duration: [0.34, 0.36]
        # A one-step reach window (the control step is 0.02 s): with 0.1 s the swing feet land in
        # the window's five steps, where r_reach is largest on the target, and the per-step
        # Hamming distance cannot fall below ~0.14 (docs/results.md, ninth and twenty-eighth sessions).
        delta: 0.02
        stride_length: [0.0, 0.3]
        stance_width: [0.1, 0.3]
        foot_x: null                                 # nominal footholds: the feet at the default pose
        foot_side: [1, -1, 1, -1]
        foot_pair: [0, 0, 1, 1]
        foot_offset: [-0.15, 0.15]
        heading: [-3.14159, 3.14159]
        yaw_rate: [-3.14159, 3.14159]
        curved_fraction: 0.5
        # Curved plans a planted foot can follow: each gait's yaw rates scaled so that no stance
        # turns more than 0.5 rad (null: the paper's U[-pi, pi] rad/s for every gait; docs/results.md).
        max_stance_turn: 0.5
        min_lateral_gap: null                        # e.g. 0.1 m: no pair's footholds crossed or closer (docs/results.md)
        resample_plan_on_reset: false
        switch_gait: false
        advance_requires_contact: true
        progress_threshold: 0.3
        max_overdue_s: 1.0

  observations:
    policy:
      enable_corruption: true
      terms:
        base_ang_vel: {func: base_ang_vel, scale: 0.25, noise: {type: uniform, low: -0.2, high: 0.2}}
        projected_gravity: {func: projected_gravity, noise: {type: uniform, low: -0.05, high: 0.05}}
        joint_pos: {func: joint_pos_rel, noise: {type: uniform, low: -0.01, high: 0.01}}
        joint_vel: {func: joint_vel, scale: 0.05, noise: {type: uniform, low: -1.5, high: 1.5}}
        actions: {func: last_action}
        contact_indicators: {func: contact_indicators, params: {command_name: contact_goal}}
        contact_locations: {func: contact_locations_b, params: {command_name: contact_goal}}
        time_left: {func: contact_time_left, params: {command_name: contact_goal}}
        goal_distance: {func: contact_goal_distance, params: {command_name: contact_goal}}
    critic:
      terms:
        base_lin_vel: {func: base_lin_vel}
        base_ang_vel: {func: base_ang_vel, scale: 0.25}
        projected_gravity: {func: projected_gravity}
        joint_pos: {func: joint_pos_rel}
        joint_vel: {func: joint_vel, scale: 0.05}
        actions: {func: last_action}
        contact_indicators: {func: contact_indicators, params: {command_name: contact_goal}}
        contact_locations: {func: contact_locations_b, params: {command_name: contact_goal}}
        time_left: {func: contact_time_left, params: {command_name: contact_goal}}
        goal_distance: {func: contact_goal_distance, params: {command_name: contact_goal}}
        base_height: {func: base_height}
        feet_contact: {func: ee_contact}
        feet_friction: {func: ee_friction}

  rewards:
    # The paper's contact rewards (sigma, alpha_hold are ours: the paper leaves them open).
    reach: {func: contact_reach, weight: 1.0, params: {command_name: contact_goal, sigma: 0.25}}
    hold: {func: contact_hold, weight: 1.0, params: {command_name: contact_goal, sigma: 0.25, alpha_hold: 1.0}}
    # Doubled: swing feet that stay up until the reach window (docs/results.md, twenty-ninth session).
    detach: {func: contact_detach, weight: 2.0, params: {command_name: contact_goal}}
    goal_bonus: {func: contact_goal_reached, weight: 10.0, params: {command_name: contact_goal}}
    # The paper's regularisers.
    ang_vel_xy: {func: ang_vel_xy_l2, weight: -0.05}
    joint_vel: {func: joint_vel_l2, weight: -5.0e-4}
    joint_acc: {func: joint_acc_l2, weight: -2.5e-7}
    joint_torques: {func: joint_torques_l2, weight: -1.0e-4}
    joint_deviation: {func: joint_deviation_l1, weight: -0.05}
    action_rate: {func: action_rate_l2, weight: -0.01}
    joint_limits: {func: joint_pos_limits, weight: -10.0}
    leg_contacts: {func: undesired_contacts, weight: -1.0, params: {sensor: legs}}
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
                          velocity_range: {x: [-0.2, 0.2], y: [-0.2, 0.2], yaw: [-0.2, 0.2]}}}
    reset_joints: {func: reset_joints_by_scale, mode: reset, params: {position_range: [0.8, 1.2], velocity_range: [0.0, 0.0]}}
    push: {func: push_by_setting_velocity, mode: interval, interval_range_s: [8.0, 12.0],
           params: {velocity_range: {x: [-0.3, 0.3], y: [-0.3, 0.3]}}}

agent:
  num_steps_per_env: 24
  max_iterations: 1750   # 22 min at 8192 envs on an H100 (docs/results.md, thirty-fifth session)
  save_interval: 100
  obs_groups: {actor: [policy], critic: [critic]}
  algorithm:
    learning_rate: 1.0e-3
    schedule: adaptive
    desired_kl: 0.01
    num_learning_epochs: 5
    num_mini_batches: 4
    clip_param: 0.2
    gamma: 0.99
    lam: 0.95
    value_loss_coef: 1.0
    use_clipped_value_loss: true
    entropy_coef: 0.01
    entropy_coef_final: 0.001
    entropy_decay_updates: 800
    max_grad_norm: 1.0
  actor:
    class_name: RNNModel
    rnn_type: gru
    rnn_hidden_dim: 256
    rnn_num_layers: 1
    hidden_dims: [512, 256, 128]
    activation: elu
    obs_normalization: true
    distribution_cfg: {class_name: GaussianDistribution, init_std: 1.0, std_type: scalar}
  critic:
    class_name: RNNModel
    rnn_type: gru
    rnn_hidden_dim: 256
    rnn_num_layers: 1
    hidden_dims: [512, 256, 128]
    activation: elu
    obs_normalization: true
