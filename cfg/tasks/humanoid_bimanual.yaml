# The paper's bimanual manipulation: a G1-class humanoid reposes (lift and track poses in the air)
# or reorients (turn by 45 degree pushes on the table) a box with both hands. One policy, both tasks.
name: Humanoid-Bimanual
description: G1-class humanoid reposes and reorients a box with both hands (one policy, both tasks)
seed: 42

env:
  num_envs: 4096
  episode_length_s: 20.0
  log_interval: 24
  scene:
    robot: g1_arms
    terrain: {type: plane, friction: [1.0, 0.005, 0.0001]}
    # Table top at 0.78 m, front edge 0.2 m ahead of the pelvis (the thighs reach x = 0.18): the
    # box's side faces are then within the arms' reach (tests/test_bimanual.py checks it by IK).
    table: {pos: [0.45, 0.0, 0.39], size: [0.25, 0.35, 0.39], friction: [0.8, 0.005, 0.0001]}
    # The hands' contact goals are on the box: a hand on the table is not holding it (the impact
    # penalty, which reads the same sensors, then sees only hand-box forces).
    ee_contact_with: object
    objects:
      # Rest pose: upright on the table top, centre 0.3 m ahead of the pelvis (height from the table).
      object: {shape: cuboid, size: [0.2, 0.2, 0.23], mass: 0.6, friction: [2.0, 0.005, 0.0001], pos: [0.3, 0.0, 0.895],
               on_table: true}
  # Elliptic cones with impratio 10: under the default soft pyramidal cone a squeezed box creeps
  # down between the hands at ~3.7 cm/s whatever the squeeze force (tests/test_sim.py measures it);
  # here ~0.1 cm/s, for about 25% more physics time.
  sim: {dt: 0.005, decimation: 4, iterations: 10, ls_iterations: 20, cone: elliptic, impratio: 10.0}

  actions:
    arms:
      func: JointPositionAction
      # Only the 14 arm joints; legs and waist hold the default pose by PD (the authors' setting).
      params: {joints: ".*_(shoulder_(pitch|roll|yaw)|elbow|wrist_(roll|pitch|yaw))_joint", scale: 0.35,
               use_default_offset: true, ema_alpha: 0.3}

  commands:
    object_pose:
      func: BimanualObjectCommand
      params:
        object_name: object
        tasks: [repose, reorient]
        command_duration: [1.0, 1.5]
        delta: 0.3
        contact_offset: 0.005
        pos_range: {x: [0.0, 0.1], y: [-0.15, 0.15], z: [0.05, 0.25]}
        rot_range: {roll: [-0.6, 0.6], pitch: [-0.6, 0.6], yaw: [-0.6, 0.6]}
        # Repose grips the side faces 4 cm above the box's centre: two point grips let the box
        # swing about the line through them, and with the centre of mass below that line it hangs
        # level (a scripted lift on the hands alone tilts it 0.06-0.11 rad, 0.29-0.65 rad at the
        # faces' centres; tests/test_bimanual.py, docs/results.md, sixteenth session).
        repose_contacts: [{origin: [0.0, 0.0, 0.04], direction: [0.0, 1.0, 0.0]},
                          {origin: [0.0, 0.0, 0.04], direction: [0.0, -1.0, 0.0]}]
        reorient_angle: 0.785398
        pos_threshold: 0.05
        rot_threshold: 0.2
        # A repose goal needs the box off the table: rocked onto an edge between the hands it comes
        # within 0.05 m of the curriculum's first target (5 cm up) while standing on the table, and
        # policies learnt to collect the goal bonus that way instead of lifting (twentieth session).
        goal_requires_lift: true
        max_overdue_s: 2.0

  observations:
    policy:
      enable_corruption: true
      terms:
        arm_joint_pos: {func: joint_pos_rel, params: {joints: ".*_(shoulder|elbow|wrist).*_joint"},
                        noise: {type: uniform, low: -0.01, high: 0.01}}
        arm_joint_vel: {func: joint_vel, params: {joints: ".*_(shoulder|elbow|wrist).*_joint"}, scale: 0.05,
                        noise: {type: uniform, low: -1.0, high: 1.0}}
        object_pos: {func: object_pos_b, params: {object_name: object}}
        object_quat: {func: object_quat_b, params: {object_name: object}}
        object_lin_vel: {func: object_lin_vel_b, params: {object_name: object}}
        object_ang_vel: {func: object_ang_vel_b, params: {object_name: object}, scale: 0.25}
        contact_indicators: {func: contact_indicators, params: {command_name: object_pose}}
        contact_locations: {func: contact_locations_b, params: {command_name: object_pose}}
        time_left: {func: contact_time_left, params: {command_name: object_pose}}
        contact_error: {func: contact_goal_error_b, params: {command_name: object_pose}}
        goal_delta: {func: object_goal_delta, params: {command_name: object_pose}}
        actions: {func: last_action}
    critic:
      terms:
        arm_joint_pos: {func: joint_pos_rel, params: {joints: ".*_(shoulder|elbow|wrist).*_joint"}}
        arm_joint_vel: {func: joint_vel, params: {joints: ".*_(shoulder|elbow|wrist).*_joint"}, scale: 0.05}
        object_pos: {func: object_pos_b, params: {object_name: object}}
        object_quat: {func: object_quat_b, params: {object_name: object}}
        object_lin_vel: {func: object_lin_vel_b, params: {object_name: object}}
        object_ang_vel: {func: object_ang_vel_b, params: {object_name: object}, scale: 0.25}
        contact_indicators: {func: contact_indicators, params: {command_name: object_pose}}
        contact_locations: {func: contact_locations_b, params: {command_name: object_pose}}
        time_left: {func: contact_time_left, params: {command_name: object_pose}}
        contact_error: {func: contact_goal_error_b, params: {command_name: object_pose}}
        goal_delta: {func: object_goal_delta, params: {command_name: object_pose}}
        actions: {func: last_action}
        hand_contact: {func: ee_contact}
        base_height: {func: base_height}

  rewards:
    # The paper's pose reward (its constants are ours: the paper leaves them open). eps_pos 0.05
    # rather than 0.02 keeps a usable slope at the box's resting distance from a target (~0.19 m
    # on average): lifting it to 0.05 m pays 0.29 per step more than leaving it, against 0.19 with
    # c = eps = 0.02; weight 2 lifts that above the noise of the hold and regulariser terms.
    # c_rot = eps_rot = 0.3 rather than 0.1: a first lift tilts the box a little, and under the
    # sharper 0.1 / (0.1 + dtheta) those few hundredths of a radian cost more than the lift earns
    # (benchmarks/scripted_lift.py; docs/results.md, tenth session). With params.tasks (e.g.
    # [repose]) the term pays only in those envs, so a second term can give the other task its own
    # constants: a reorient turn shifts the box 3 cm, which c_pos 0.15 punishes more than the turn
    # earns (thirty-ninth session).
    object_pose: {func: object_pose_tracking, weight: 2.0,
                  params: {command_name: object_pose, c_pos: 0.05, eps_pos: 0.05, c_rot: 0.3, eps_rot: 0.3}}
    reach: {func: contact_reach, weight: 1.0, params: {command_name: object_pose, sigma: 0.2}}
    hold: {func: contact_hold, weight: 1.0, params: {command_name: object_pose, sigma: 0.2, alpha_hold: 1.0}}
    detach: {func: contact_detach, weight: 1.0, params: {command_name: object_pose}}
    goal_bonus: {func: contact_goal_reached, weight: 10.0, params: {command_name: object_pose}}
    joint_vel: {func: joint_vel_l2, weight: -1.0e-3}
    joint_acc: {func: joint_acc_l2, weight: -2.5e-7}
    joint_torques: {func: joint_torques_l2, weight: -1.0e-4}
    action_rate: {func: action_rate_l2, weight: -0.01}
    impact: {func: ee_impact_force, weight: -0.01, params: {threshold: 50.0}}
    # Off (weight 0): the hands' press onto the table, N beyond 5 N per hand. Trained policies pin
    # the box down with 30-40 N instead of carrying it (docs/results.md, thirty-sixth session);
    # e.g. env.rewards.press_down.weight=-0.02 to penalise that. Repose envs only: penalised in
    # every env, a policy lost its reorient turns within 50 iterations (thirty-eighth session).
    press_down: {func: ee_downward_force, weight: 0.0,
                 params: {threshold: 5.0, command_name: object_pose, tasks: [repose]}}
    termination: {func: is_terminated, weight: -100.0}

  terminations:
    time_out: {func: time_out, time_out: true}
    object_dropped: {func: object_dropped, params: {object_name: object, minimum_height: 0.68}}   # 0.1 m below the top
    # A box knocked onto its side on the table (remove for a sphere: `env.terminations.object_tipped=null`).
    object_tipped: {func: object_tipped, params: {object_name: object, max_tilt: 1.0, max_lift: 0.03}}
    robot_fell: {func: root_height_below, params: {minimum_height: 0.5}}

  curriculum:
    # Repose targets start as one short lift of the box as it stands (scale 0: 5 cm up, no turn);
    # each env's ranges widen by a tenth after a repose episode with 3 goals and narrow after one
    # with none, up to the ranges above. play.py evaluates the full ranges.
    repose_ranges: {func: PoseRangeCurriculum, params: {command_name: object_pose, start: 0.0, step: 0.1,
                                                        success_goals: 3.0, failure_goals: 1.0}}

  events:
    # Off (null). cfg/recipes/displaced_starts.yaml fills it in: a share of the episodes start with
    # the box at rest on the table shifted and turned from its rest pose, as a box lost from the
    # hands lands (docs/results.md, fifty-seventh session). Its place here, before hands_on_object,
    # lets the held starts place the box themselves.
    object_displaced: null
    # Off (fraction 0). fraction > 0 starts that share of the episodes as repose with both hands
    # squeezing the box, `lift` m up: reference-state starts for the first lift (docs/experiments.md),
    # e.g. env.events.hands_on_object.params.fraction=0.25. Squeezed 6 cm in (9 N a hand): the
    # event's 2 cm (3 N) loses the box within 0.7 s under training's action noise (docs/results.md,
    # thirty-seventh session).
    hands_on_object: {func: ResetHandsOnObject, mode: reset, params: {fraction: 0.0, lift: 0.05, squeeze: 0.06}}
    object_friction: {func: randomize_friction, mode: startup, params: {friction_range: [1.5, 2.5], geoms: object}}
    motor_strength: {func: randomize_actuator_gains, mode: startup,
                     params: {kp_scale_range: [0.9, 1.1], kd_scale_range: [0.9, 1.1]}}

agent:
  num_steps_per_env: 24
  max_iterations: 1000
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
