"""Bimanual manipulation: object geometry, pose goals and rewards, scenes for every shape."""

from __future__ import annotations

import json
import math

import mujoco
import numpy as np
import pytest
import torch

from contact_explicit.mdp import manipulation as mterms
from contact_explicit.rl.runner import make_env
from contact_explicit.sim import SceneCfg, build_scene
from contact_explicit.sim.kinematics import gravity_held_targets, site_ik
from contact_explicit.sim.objects import ObjectCfg, TableCfg, contact_locations
from contact_explicit.utils.config import ConfigError
from contact_explicit.utils.math import (
    quat_angle_error,
    quat_apply,
    quat_conjugate,
    quat_from_euler_xyz,
    quat_mul,
    yaw_from_quat,
)
from tests.conftest import FlailPolicy, small_task, train_and_play

from scripted_lift import ScriptedHands, arm_chains, lift_trial

SHAPES = [("cuboid", [0.2, 0.2, 0.23]), ("cylinder", [0.06, 0.2]), ("sphere", [0.07])]


def _surface_distance(shape: str, size: list[float], p: np.ndarray) -> np.ndarray:
    """Signed distance of points (n, 3) to the exact primitive surface (object frame)."""
    if shape == "cuboid":
        q = np.abs(p) - np.array(size) / 2
        return np.linalg.norm(np.maximum(q, 0), axis=1) + np.minimum(q.max(axis=1), 0)
    if shape == "cylinder":
        r, h = size
        d = np.stack([np.linalg.norm(p[:, :2], axis=1) - r, np.abs(p[:, 2]) - h / 2], axis=1)
        return np.linalg.norm(np.maximum(d, 0), axis=1) + np.minimum(d.max(axis=1), 0)
    return np.linalg.norm(p, axis=1) - size[0]


@pytest.mark.parametrize("shape,size", SHAPES)
@pytest.mark.parametrize("offset", [0.0, 0.005])
def test_contact_points_lie_on_the_surface(shape, size, offset):
    rng = np.random.default_rng(0)
    directions = rng.normal(size=(64, 3))
    origins = rng.uniform(-0.02, 0.02, size=(64, 3))
    points = contact_locations(ObjectCfg(shape=shape, size=size), origins, directions, offset)
    dist = _surface_distance(shape, size, points)
    # Meshes approximate curved surfaces: allow the chord error of the tessellation.
    tol = 1e-6 if shape == "cuboid" else 2e-3
    assert np.abs(dist - offset).max() < tol + (1e-6 if offset == 0 else 0.0005)


def test_box_face_points_for_the_hands(bimanual_env):
    pts = contact_locations(ObjectCfg(), np.zeros((2, 3)), np.array([[0, 1, 0], [0, -1, 0]]), 0.005)
    assert np.allclose(pts, [[0, 0.105, 0], [0, -0.105, 0]], atol=1e-9)
    # The command's locations are where the hands' sites (sphere centres, r 0.035) are when the
    # hands touch those points: repose 4 cm above the faces' centres, reorient 6.5 cm towards the robot.
    local = bimanual_env.command_manager.get("object_pose").local_contacts
    assert torch.allclose(local[0], torch.tensor([[0.0, 0.14, 0.04], [0.0, -0.14, 0.04]]), atol=1e-6)
    assert torch.allclose(local[1], torch.tensor([[-0.065, 0.14, 0.0], [-0.065, -0.14, 0.0]]), atol=1e-6)


def test_the_arms_reach_the_reorient_points_over_a_whole_turn():
    # With the regrasp a hold turns the box's faces from 0 to 45 degrees or from -45 to 0 against
    # the nominal (hand) sides: both hands must reach their points over that whole range. (From the
    # faces' centres, or 5 cm off-centre the other way, the forward hand falls 4-12 cm short at 45.)
    # Beyond it the forward hand falls short: at 75 degrees by about 4 cm.
    from reorient_turns import reach_errors

    err = reach_errors(ScriptedHands("Humanoid-Bimanual-Reorient"), [-75, -45, -30, -15, 0, 15, 30, 45, 75])
    assert err[1:-1].max() < 0.002, err
    assert err[0, 0] > 0.02 and err[-1, 1] > 0.02 and err[0, 1] < 0.002 and err[-1, 0] < 0.002, err


def test_bad_objects_are_rejected():
    with pytest.raises(ConfigError, match="unknown object shape 'cone'; valid: cuboid, cylinder, sphere"):
        ObjectCfg(shape="cone")
    with pytest.raises(ConfigError, match=r"object shape 'cylinder' needs size = 2 positive values .* got \[0.1\]"):
        ObjectCfg(shape="cylinder", size=[0.1])
    with pytest.raises(ConfigError, match=r"needs size = 3 positive values .* got \[0.2, -0.2, 0.2\]"):
        ObjectCfg(shape="cuboid", size=[0.2, -0.2, 0.2])
    with pytest.raises(ConfigError, match="unknown object shape 'cube'"):
        small_task("Humanoid-Bimanual", 2, ("env.scene.objects.object.shape=cube",))


@pytest.mark.parametrize("shape,size", SHAPES)
def test_scene_builds_for_each_shape(shape, size):
    obj = ObjectCfg(shape=shape, size=size, pos=[0.3, 0.0, 2.0], on_table=True)
    table = TableCfg()
    scene = build_scene(SceneCfg(robot="g1_arms", table=table, objects={"object": obj}))
    m = scene.model
    gid = m.geom("object").id
    assert m.body_mass[m.geom_bodyid[gid]] == pytest.approx(0.6)
    assert m.geom("table").id >= 0 and m.joint("object").id >= 0
    # on_table: the object rests upright on the top whatever its shape (pos z is replaced)
    assert m.body("object").pos == pytest.approx([0.3, 0.0, table.top + obj.half_height])


def test_object_on_table_needs_a_table():
    with pytest.raises(ConfigError, match="scene.objects.box.on_table is true but the scene has no table"):
        SceneCfg(robot="g1_arms", objects={"box": ObjectCfg(on_table=True)})


@pytest.fixture(scope="module")
def bimanual_env():
    torch.manual_seed(0)
    return make_env(small_task("Humanoid-Bimanual", 4), device="cpu", verbose=False)


def test_observation_sizes(bimanual_env):
    env = bimanual_env
    # arm q, qd 14 + 14, object pose and velocity 3 + 4 + 3 + 3, indicators 4, locations 12,
    # time left 1, contact error 6, goal deltas 14, last action 14
    assert env.observation_manager.group_dims["policy"] == 28 + 13 + 4 + 12 + 1 + 6 + 14 + 14
    assert env.num_actions == 14


def test_pose_errors_and_reward_on_hand_set_targets(bimanual_env):
    env = bimanual_env
    env.reset()
    cmd = env.command_manager.get("object_pose")
    obj = env.objects["object"]
    cmd.target_pos.copy_(obj.pos_w + torch.tensor([0.03, 0.0, 0.04]))        # 5 cm away
    zero = torch.zeros(4)
    cmd.target_quat.copy_(quat_mul(obj.quat_w, quat_from_euler_xyz(zero, zero, torch.full((4,), 0.3))))  # 0.3 rad
    assert torch.allclose(cmd.pos_error, torch.full((4,), 0.05), atol=1e-5)
    assert torch.allclose(cmd.rot_error, torch.full((4,), 0.3), atol=1e-4)
    r = mterms.object_pose_tracking(env, "object_pose", c_pos=0.02, eps_pos=0.02, c_rot=0.1, eps_rot=0.1)
    assert torch.allclose(r, torch.full((4,), 0.02 / 0.07 + 0.1 / 0.4), atol=1e-4)
    # Per task: two terms with their own constants, each paid only in its task's envs.
    saved_task = cmd.task.clone()
    cmd.task.copy_(torch.tensor([0, 1, 1, 0]))                  # repose, reorient, reorient, repose
    try:
        repose = mterms.object_pose_tracking(env, "object_pose", c_pos=0.15, eps_pos=0.05, c_rot=0.3,
                                             eps_rot=0.3, tasks=["repose"])
        reorient = mterms.object_pose_tracking(env, "object_pose", c_pos=0.05, eps_pos=0.05, c_rot=0.3,
                                               eps_rot=0.3, tasks=["reorient"])
        assert repose.tolist() == pytest.approx([0.15 / 0.1 + 0.3 / 0.6, 0.0, 0.0, 0.15 / 0.1 + 0.3 / 0.6], abs=1e-3)
        assert reorient.tolist() == pytest.approx([0.0, 0.05 / 0.1 + 0.3 / 0.6, 0.05 / 0.1 + 0.3 / 0.6, 0.0], abs=1e-3)
        with pytest.raises(ConfigError, match=r"unknown task\(s\) \['turn'\].*valid: repose, reorient"):
            mterms.object_pose_tracking(env, "object_pose", 0.05, 0.05, 0.3, 0.3, tasks=["turn"])
    finally:
        cmd.task.copy_(saved_task)


def test_downward_force_penalty_counts_only_pressing_beyond_the_threshold(bimanual_env):
    env = bimanual_env
    adr = env.robot._ee_force                                   # (num_ee, 3) sensordata addresses
    saved = env.sim.sensordata[:, adr].clone()
    # World-frame net forces of the two hands: pressing down 30 N and 2 N; carrying 5 N; pushing
    # sideways only; pressing 12 N and 8 N.
    forces = torch.tensor([[[0.0, -10.0, -30.0], [0.0, 10.0, -2.0]],
                           [[1.0, -3.0, 5.0], [0.0, 3.0, 5.0]],
                           [[0.0, -40.0, 0.0], [0.0, 40.0, 0.0]],
                           [[0.0, 0.0, -12.0], [0.0, 0.0, -8.0]]])
    env.sim.sensordata[:, adr] = forces
    try:
        assert mterms.ee_downward_force(env).tolist() == pytest.approx([32.0, 0.0, 0.0, 20.0])
        assert mterms.ee_downward_force(env, threshold=10.0).tolist() == pytest.approx([20.0, 0.0, 0.0, 2.0])
        # Only the repose envs (0 and 2 here) pay when the term names the task.
        cmd = env.command_manager.get("object_pose")
        saved_task = cmd.task.clone()
        cmd.task.copy_(torch.tensor([0, 1, 0, 1]))
        try:
            assert mterms.ee_downward_force(env, command_name="object_pose", tasks=["repose"]).tolist() == \
                pytest.approx([32.0, 0.0, 0.0, 0.0])
            assert mterms.ee_downward_force(env, command_name="object_pose", tasks=["reorient"]).tolist() == \
                pytest.approx([0.0, 0.0, 0.0, 20.0])
            assert mterms.ee_downward_force(env, command_name="object_pose", tasks=["repose", "reorient"]).tolist() == \
                pytest.approx([32.0, 0.0, 0.0, 20.0])
            with pytest.raises(ConfigError, match=r"unknown task\(s\) \['lift'\].*valid: repose, reorient"):
                mterms.ee_downward_force(env, command_name="object_pose", tasks=["lift"])
            with pytest.raises(ConfigError, match="need a command_name"):
                mterms.ee_downward_force(env, tasks=["repose"])
        finally:
            cmd.task.copy_(saved_task)
    finally:
        env.sim.sensordata[:, adr] = saved


def test_repose_goal_advances_within_threshold(bimanual_env):
    env = bimanual_env
    env.reset()
    cmd = env.command_manager.get("object_pose")
    cmd.set_range_scale(1.0)                           # targets from the full ranges, all different
    cmd.task.fill_(0)                                  # repose everywhere
    cmd.row.fill_(1)                                   # holding
    cmd._refresh()
    obj = env.objects["object"]
    cmd.target_pos.copy_(obj.pos_w)
    cmd.target_quat.copy_(obj.quat_w)
    cmd.target_pos[0, 2] += 0.2                        # env 0 is far from its target
    # Both hands touch the box, except in env 3 (one hand off): there the box is not held. The box
    # is in the air, except in env 2 (still on the table): there it is not lifted.
    found = env.sim.sensordata[:, env.robot._ee_found].clone()
    env.sim.sensordata[:, env.robot._ee_found] = torch.tensor([[1.0, 1.0]] * 3 + [[1.0, 0.0]])
    support = env.sim.sensordata[:, obj._support_adr].clone()
    env.sim.sensordata[:, obj._support_adr] = torch.tensor([0.0, 0.0, 4.0, 0.0])
    # Mid-command (a second left) nothing is reached: a goal is judged as a hold command ends.
    cmd.time_left_contact.fill_(1.0)
    env.command_manager.compute(env.step_dt)
    assert cmd.goal_reached.tolist() == [0.0] * 4
    nxt = cmd.next_target_pos.clone()
    cmd.time_left_contact.fill_(0.0)
    env.command_manager.compute(env.step_dt)
    assert cmd.goal_reached.tolist() == [0.0, 1.0, 0.0, 0.0]
    assert torch.equal(cmd.target_pos[1], nxt[1])      # the next target became current
    assert not torch.equal(cmd.next_target_pos[1], nxt[1])
    assert torch.equal(cmd.target_pos[2:], obj.pos_w[2:])  # envs 2 and 3 keep theirs
    # With goals judged at once, the same pose counts mid-command.
    cmd.params.repose_goal_per_command = False
    try:
        cmd.target_pos.copy_(obj.pos_w)
        cmd.target_quat.copy_(obj.quat_w)
        cmd.time_left_contact.fill_(1.0)
        env.command_manager.compute(env.step_dt)
        assert cmd.goal_reached.tolist() == [1.0, 1.0, 0.0, 0.0]
        # Without the lift condition the box standing on the table counts too.
        cmd.params.goal_requires_lift = False
        cmd.target_pos.copy_(obj.pos_w)
        cmd.target_quat.copy_(obj.quat_w)
        env.command_manager.compute(env.step_dt)
        assert cmd.goal_reached.tolist() == [1.0, 1.0, 1.0, 0.0]
    finally:
        cmd.params.repose_goal_per_command = True
        cmd.params.goal_requires_lift = True
        env.sim.sensordata[:, env.robot._ee_found] = found
        env.sim.sensordata[:, obj._support_adr] = support


def test_reorient_turns_by_the_angle_per_hold_from_the_objects_heading(bimanual_env):
    env = bimanual_env
    env.reset()
    cmd = env.command_manager.get("object_pose")
    cmd.task.fill_(1)
    cmd.row.fill_(0)
    cmd.turns.zero_()
    cmd._refresh()
    assert not cmd.indicator.any() and cmd.next_indicator.all()
    # The box stands turned by 0, 0.1, 0.3 and -0.2 rad (a missed or overshot turn).
    obj = env.objects["object"]
    heading = torch.tensor([0.0, 0.1, 0.3, -0.2])
    zero = torch.zeros(4)
    turned = quat_mul(obj.default_quat.expand(4, 4), quat_from_euler_xyz(zero, zero, heading))
    obj.write_state(torch.ones(4, dtype=torch.bool), obj.default_pos.expand(4, 3), turned)
    env.sim.forward()
    # Detach command over with the hands off the object: each hold asks for 45 degrees more than
    # the heading the box has now, and plans the turn after it 90 degrees on.
    cmd.time_left_contact.fill_(0.0)
    env.command_manager.compute(env.step_dt)
    assert cmd.indicator.all()
    assert cmd.turns.tolist() == [1.0] * 4
    assert torch.allclose(cmd.rot_error, torch.full((4,), math.pi / 4), atol=1e-4)
    assert torch.allclose(yaw_from_quat(cmd.target_quat), heading + math.pi / 4, atol=1e-4)
    assert torch.allclose(yaw_from_quat(cmd.next_target_quat), heading + math.pi / 2, atol=1e-4)
    assert torch.allclose(cmd.target_pos, obj.default_pos.expand(4, 3))


def test_goal_delta_reads_a_turn_the_same_past_half_a_turn_and_for_either_quaternion(bimanual_env):
    env = bimanual_env
    env.reset()
    cmd = env.command_manager.get("object_pose")
    obj = env.objects["object"]
    zero = torch.zeros(4)
    # Boxes turned by 0.1, 3.0, 3.3 and -2.9 rad: quat_from_euler_xyz gives the 3.3 rad one w < 0,
    # as MuJoCo's integration leaves a box turned on past half a turn, while the hold's target is
    # built from the wrapped heading (-2.98 rad). Each is written once as q and once as -q.
    heading = torch.tensor([0.1, 3.0, 3.3, -2.9])
    turned = quat_mul(obj.default_quat.expand(4, 4), quat_from_euler_xyz(zero, zero, heading))
    assert turned[2, 0] < 0
    half_turn, quarter_turn = math.pi / 8, math.pi / 4     # half-angles of the 45 and 90 degree turns
    expected = torch.tensor([math.cos(half_turn), 0.0, 0.0, math.sin(half_turn),
                             math.cos(quarter_turn), 0.0, 0.0, math.sin(quarter_turn)]).expand(4, 8)
    for sign in (1.0, -1.0):
        cmd.task.fill_(1)
        cmd.row.fill_(0)
        cmd.turns.zero_()
        cmd._refresh()
        obj.write_state(torch.ones(4, dtype=torch.bool), obj.default_pos.expand(4, 3), sign * turned)
        env.sim.forward()
        cmd.time_left_contact.fill_(0.0)
        env.command_manager.compute(env.step_dt)       # the hold begins: 45 degrees on, then 90
        delta = mterms.object_goal_delta(env, "object_pose")
        quats = torch.cat([delta[:, 3:7], delta[:, 10:14]], dim=1)
        assert torch.allclose(quats, expected, atol=1e-4), (sign, quats)


def test_reorient_plan_starts_from_the_heading_a_reset_event_leaves(bimanual_env):
    from contact_explicit.mdp.events import reset_object_pose_uniform

    env = bimanual_env
    env.reset()
    cmd = env.command_manager.get("object_pose")
    obj = env.objects["object"]
    everyone = torch.ones(4, dtype=torch.bool)
    reset_object_pose_uniform(env, everyone, {"yaw": (0.5, 0.5)})
    assert torch.allclose(cmd.heading, torch.full((4,), 0.5), atol=1e-5)
    assert torch.equal(obj.pos_w, obj.default_pos.expand(4, 3))
    probs = cmd._task_probs.clone()
    cmd._task_probs.copy_(torch.tensor([0.0, 1.0]))                    # reorient in every env
    try:
        cmd.reset(everyone)
    finally:
        cmd._task_probs.copy_(probs)
    # Until the first hold the target is the box as it stands; then one turn from its heading.
    assert torch.allclose(cmd.rot_error, torch.zeros(4), atol=1e-3)
    assert torch.allclose(yaw_from_quat(cmd.next_target_quat), torch.full((4,), 0.5 + math.pi / 4), atol=1e-4)
    # The contact points are turned for that hold: the multiple of 90 degrees nearest 0.5 + 22.5 degrees.
    assert torch.allclose(cmd.grasp_yaw, torch.full((4,), math.pi / 2))
    # A box the reset left shifted on the table turns where it stands: the turns' targets are at
    # its start position (rest height), not back at the rest position.
    reset_object_pose_uniform(env, everyone, {"x": (0.04, 0.04), "y": (-0.06, -0.06), "yaw": (0.5, 0.5)})
    cmd._task_probs.copy_(torch.tensor([0.0, 1.0]))
    try:
        cmd.reset(everyone)
    finally:
        cmd._task_probs.copy_(probs)
    start = obj.default_pos + torch.tensor([0.04, -0.06, 0.0])
    assert torch.allclose(cmd.target_pos, start.expand(4, 3), atol=1e-5)
    assert torch.allclose(cmd.next_target_pos, start.expand(4, 3), atol=1e-5)
    assert torch.allclose(cmd.pos_error, torch.zeros(4), atol=1e-5)
    cmd.task.fill_(1)
    cmd._plan_turn(everyone, cmd.heading)                 # a later hold: still there
    assert torch.allclose(cmd.target_pos, start.expand(4, 3), atol=1e-5)
    with pytest.raises(ConfigError, match="unknown object 'box'.*object"):
        reset_object_pose_uniform(env, everyone, {"yaw": (0.0, 0.0)}, object_name="box")
    with pytest.raises(ConfigError, match="unknown range key 'heading'"):
        reset_object_pose_uniform(env, everyone, {"heading": (0.0, 0.0)})
    env.reset()


def test_reorient_regrasps_so_each_hand_keeps_to_its_side(bimanual_env):
    env = bimanual_env
    env.reset()
    cmd = env.command_manager.get("object_pose")
    obj = env.objects["object"]
    # Four holds ending with the box turned 0, 45, 90 and 135 degrees, the turn done and both hands on it.
    heading = torch.tensor([0.0, 1.0, 2.0, 3.0]) * math.pi / 4
    zero = torch.zeros(4)
    turned = quat_mul(obj.default_quat.expand(4, 4), quat_from_euler_xyz(zero, zero, heading))
    obj.write_state(torch.ones(4, dtype=torch.bool), obj.default_pos.expand(4, 3), turned)
    env.sim.forward()
    cmd.task.fill_(1)
    cmd.row.fill_(1)
    cmd.grasp_yaw.zero_()
    cmd._refresh()
    assert cmd.indicator.all()
    cmd.target_pos.copy_(obj.pos_w)
    cmd.target_quat.copy_(obj.quat_w)
    cmd.time_left_contact.fill_(0.0)
    found = env.sim.sensordata[:, env.robot._ee_found].clone()
    env.sim.sensordata[:, env.robot._ee_found] = 1.0
    env.command_manager.compute(env.step_dt)
    env.sim.sensordata[:, env.robot._ee_found] = found
    assert not cmd.indicator.any()                     # detach: the hands go to their new points
    # The square box maps onto itself every 90 degrees: the points turn by the multiple of 90
    # degrees nearest the middle of the next turn, so they straddle the nominal ones over it.
    assert torch.allclose(cmd.grasp_yaw, torch.tensor([0.0, 1.0, 1.0, 2.0]) * math.pi / 2)
    rel = cmd.location - obj.pos_w[:, None, :]        # (envs, hands, 3)
    assert (rel[:, 0, 1] > 0.05).all() and (rel[:, 1, 1] < -0.05).all(), rel
    assert torch.allclose(rel.norm(dim=-1), torch.full((4, 2), math.hypot(0.065, 0.14)), atol=1e-5)
    # Without the regrasp the left hand's point would face the robot after a 90 degree turn.
    cmd.params.reorient_regrasp = False
    try:
        assert float(cmd._grasp_yaw_for(heading)[2]) == 0.0
    finally:
        cmd.params.reorient_regrasp = True


def test_only_a_reorient_turn_not_made_is_a_missed_goal(bimanual_env):
    env = bimanual_env
    env.reset()
    cmd = env.command_manager.get("object_pose")
    obj = env.objects["object"]
    # Every env's contact command has been due for max_overdue_s. Env 0: reorient hold with the
    # turn done; env 1: reorient hold, the box far from its target; env 2: repose hold, far from
    # its target; env 3: reorient detach with the hands still on the box.
    cmd.task.copy_(torch.tensor([1, 1, 0, 1]))
    cmd.row.copy_(torch.tensor([1, 1, 1, 0]))
    cmd._refresh()
    cmd.target_pos.copy_(obj.pos_w)
    cmd.target_quat.copy_(obj.quat_w)
    cmd.target_pos[1:3, 2] += 0.2
    zero = torch.zeros(1)
    cmd.target_quat[1] = quat_mul(obj.quat_w[1:2], quat_from_euler_xyz(zero, zero, torch.full((1,), 0.3)))[0]
    cmd.time_left_contact.fill_(-cmd.params.max_overdue_s)
    cmd.overdue.fill_(cmd.params.max_overdue_s)
    found = env.sim.sensordata[:, env.robot._ee_found].clone()
    env.sim.sensordata[:, env.robot._ee_found] = 1.0
    env.command_manager.compute(env.step_dt)
    env.sim.sensordata[:, env.robot._ee_found] = found
    assert cmd.goal_reached.tolist() == [1.0, 0.0, 0.0, 0.0]
    assert cmd.goal_missed.tolist() == [0.0, 1.0, 0.0, 0.0]
    assert cmd.row.tolist() == [2, 2, 2, 1]           # every command moved on
    # Both reorient holds ended, the turn made or given up, with the errors they ended with; the
    # repose target not reached is no goal's end, nor is a detach command.
    assert cmd.goal_ended.tolist() == [True, True, False, False]
    assert cmd.goal_end_pos_error[:2].tolist() == pytest.approx([0.0, 0.2], abs=1e-5)
    assert cmd.goal_end_rot_error[:2].tolist() == pytest.approx([0.0, 0.3], abs=1e-3)


def test_shapes_yaw_symmetry():
    assert ObjectCfg(shape="cuboid", size=[0.2, 0.2, 0.23]).yaw_symmetry == pytest.approx(math.pi / 2)
    assert ObjectCfg(shape="cuboid", size=[0.3, 0.2, 0.23]).yaw_symmetry == pytest.approx(math.pi)
    assert ObjectCfg(shape="cylinder", size=[0.1, 0.2]).yaw_symmetry == 0.0
    assert ObjectCfg(shape="sphere", size=[0.1]).yaw_symmetry == 0.0


def test_object_support_sensor_on_known_scenes(bimanual_env):
    """World 0's box rests on the table, world 1's hangs 10 cm above it, world 2's lies on the floor
    beside the table, world 3's starts 5 mm above the top (it falls 2 mm in the step); plain
    MuJoCo on the same model and states gives the answer too."""
    env = bimanual_env
    env.reset()
    obj = env.objects["object"]
    q, rest = obj._q, obj.default_pos
    obj.sim.qvel[:, obj._v:obj._v + 6] = 0.0
    obj.sim.qpos[1, q + 2] = float(rest[2]) + 0.10
    obj.sim.qpos[2, q:q + 3] = torch.tensor([float(rest[0]), 0.8, obj.cfg.half_height - 0.001])
    obj.sim.qpos[3, q + 2] = float(rest[2]) + 0.005
    env.sim.step()                                     # contact sensors are computed in a step (0.02 s)
    assert obj.supported.tolist() == [True, False, True, False]
    m, d = env.scene.model, mujoco.MjData(env.scene.model)
    adr = obj._support_adr
    for w, expected in enumerate([True, False, True, False]):
        d.qpos[:] = env.sim.qpos[w].numpy()
        mujoco.mj_forward(m, d)
        assert (d.sensordata[adr] > 0) == expected, w


def test_object_drop_terminates(bimanual_env):
    env = bimanual_env
    env.reset()
    obj = env.objects["object"]
    obj.sim.qpos[1, obj._q + 2] = 0.3                  # env 1's box on the floor
    assert mterms.object_dropped(env, minimum_height=0.68).tolist() == [False, True, False, False]


def test_tipped_box_terminates_only_when_lying_on_the_table(bimanual_env):
    env = bimanual_env
    env.reset()
    obj = env.objects["object"]
    q, rest_z = obj._q, float(obj.default_pos[2])
    side = [math.cos(math.pi / 4), math.sin(math.pi / 4), 0.0, 0.0]        # 90 degrees about x
    tilted = [math.cos(0.6 / 2), 0.0, math.sin(0.6 / 2), 0.0]              # 0.6 rad about y
    obj.sim.qpos[1, q + 3:q + 7] = torch.tensor(side)                        # on its side, on the table
    obj.sim.qpos[1, q + 2] = rest_z - 0.015
    obj.sim.qpos[2, q + 3:q + 7] = torch.tensor(side)                        # same tilt, lifted 0.2 m
    obj.sim.qpos[2, q + 2] = rest_z + 0.2
    obj.sim.qpos[3, q + 3:q + 7] = torch.tensor(tilted)                      # a repose tilt on the table
    env.sim.forward()
    assert torch.allclose(mterms.object_tilt(obj.quat_w), torch.tensor([0.0, math.pi / 2, math.pi / 2, 0.6]), atol=1e-4)
    assert mterms.object_tipped(env, max_tilt=1.0, max_lift=0.03).tolist() == [False, True, False, False]
    assert "object_tipped" in env.termination_manager.terms


def test_one_hot_baseline_sees_task_and_size_not_contacts():
    env = make_env(small_task("Humanoid-Bimanual-OneHot", 2), device="cpu", verbose=False)
    terms = env.observation_manager.groups["policy"].cfgs
    funcs = {c.func.__name__ for c in terms.values()}
    assert {"task_one_hot", "object_size"} <= funcs
    assert not funcs & {"contact_indicators", "contact_locations_b", "contact_time_left", "contact_goal_error_b"}
    size = mterms.object_size(env)
    assert torch.allclose(size[0], torch.tensor([0.2, 0.2, 0.23]))


def test_bimanual_trains_and_plays(tmp_path, capsys):
    metrics = train_and_play(tmp_path, "Humanoid-Bimanual-Repose", num_envs=2, play_steps=40)
    out = capsys.readouterr().out
    progress = next(line for line in out.splitlines() if line.startswith("[Humanoid-Bimanual-Repose] it 1/1"))
    assert "  repose_ranges 0.00  " in progress                 # the curriculum's scale, while training
    assert "curricula off for evaluation: repose_ranges" in out
    assert 0.0 <= metrics["hamming_distance"] <= 1.0
    assert metrics["object_pos_error"] > 0.0 and 0.0 <= metrics["object_rot_error"] <= math.pi

def _target_offsets(cmd, draws: int = 64) -> tuple[torch.Tensor, torch.Tensor]:
    """Repose targets drawn ``draws`` times for every env, as position offsets from rest
    (draws, num_envs, 3) and rotation angles from rest (draws, num_envs)."""
    pos, quat = zip(*(cmd._repose_target() for _ in range(draws)))
    pos, quat = torch.stack(pos), torch.stack(quat)
    rest_quat = cmd.object.default_quat.expand_as(quat)
    return pos - cmd.object.default_pos, quat_angle_error(quat.reshape(-1, 4), rest_quat.reshape(-1, 4)).view(draws, -1)


def test_repose_targets_lie_in_the_configured_ranges(bimanual_env):
    cmd = bimanual_env.command_manager.get("object_pose")
    cmd.set_range_scale(1.0)
    d, angle = _target_offsets(cmd)
    d = d.reshape(-1, 3)
    assert ((d[:, 0] >= 0.0) & (d[:, 0] <= 0.1)).all() and ((d[:, 1] >= -0.15) & (d[:, 1] <= 0.15)).all()
    assert ((d[:, 2] >= 0.05) & (d[:, 2] <= 0.25)).all()
    assert d[:, 2].max() > 0.24 and d[:, 1].min() < -0.14 and angle.max() > 0.9   # the ranges are filled
    # roll, pitch, yaw each within 0.6 rad: the composed rotation is at most their sum, 1.8 rad
    assert angle.max() <= 1.8 + 1e-5 and angle.mean() > 0.3


def test_range_curriculum_starts_with_a_short_lift_and_moves_each_env_by_its_episodes():
    env = make_env(small_task("Humanoid-Bimanual", 4), device="cpu", verbose=False)
    cmd = env.command_manager.get("object_pose")
    term = env.curriculum_manager.terms["repose_ranges"]
    # Start (scale 0): every target is the ranges' point nearest the rest pose, 5 cm straight up.
    d, angle = _target_offsets(cmd)
    assert torch.allclose(d, torch.tensor([0.0, 0.0, 0.05]).expand_as(d), atol=1e-6) and angle.max() < 1e-3

    def episodes_end(goals: list[float], ended: list[bool], tasks=(0, 0, 0, 0)) -> list[float]:
        cmd.task[:] = torch.tensor(tasks)
        cmd.metrics["pose_goals_reached"][:] = torch.tensor(goals)
        mean = float(term(env, torch.tensor(ended)))
        assert mean == pytest.approx(float(cmd.range_scale.mean()))   # the logged value
        return cmd.range_scale.tolist()

    # An env's first episode, cut short by training's random start lengths, is not judged ...
    assert episodes_end([3, 5, 3, 3], [True, True, True, False]) == pytest.approx([0.0] * 4)
    assert episodes_end([3, 3, 3, 3], [False, False, False, True]) == pytest.approx([0.0] * 4)
    # ... the next are: 3 goals widen by a tenth, none narrows (not below start), 1-2 keep; only ended episodes count.
    assert episodes_end([3, 5, 0, 3], [True, True, True, False]) == pytest.approx([0.1, 0.1, 0.0, 0.0])
    d, _ = _target_offsets(cmd)
    assert (d[:, :2, 1].abs() <= 0.015 + 1e-6).all() and (d[:, :2, 2] <= 0.07 + 1e-6).all()
    assert d[:, :2, 1].abs().max() > 0.014                        # envs 0 and 1 draw from a tenth of the ranges ...
    assert torch.allclose(d[:, 2:], torch.tensor([0.0, 0.0, 0.05]).expand_as(d[:, 2:]), atol=1e-6)   # ... 2 and 3 not
    assert episodes_end([1, 0, 2, 0], [True] * 4) == pytest.approx([0.1, 0.0, 0.0, 0.0])
    # A reorient episode leaves its env's repose ranges as they are.
    assert episodes_end([5, 5, 5, 0], [True] * 4, tasks=(1, 0, 1, 1)) == pytest.approx([0.1, 0.1, 0.0, 0.0])
    for _ in range(12):
        scales = episodes_end([4, 4, 4, 4], [True] * 4)
    assert scales == pytest.approx([1.0] * 4)                     # capped at the configured ranges
    with pytest.raises(ConfigError, match="range scale must be in"):
        cmd.set_range_scale(1.5)
    pos, quat = cmd._repose_target()
    assert pos.shape == (4, 3) and torch.allclose(quat.norm(dim=1), torch.ones(4), atol=1e-5)


def test_range_curriculum_draws_a_share_of_episodes_on_the_full_ranges_that_leave_the_scale_alone():
    env = make_env(small_task("Humanoid-Bimanual", 4, overrides=(
        "env.curriculum.repose_ranges.params.full_range_share=1.0",)), device="cpu", verbose=False)
    cmd = env.command_manager.get("object_pose")
    term = env.curriculum_manager.terms["repose_ranges"]
    assert not cmd.full_range.any()                               # before any episode has ended: the scale's
    cmd.task[:] = 0
    term(env, torch.tensor([True] * 4))                           # the first episodes, not judged
    cmd.full_range[:] = False
    cmd.metrics["pose_goals_reached"][:] = torch.tensor([3.0, 3.0, 0.0, 0.0])
    term(env, torch.tensor([True, True, True, False]))
    # Judged at their scale (0.0) and then drawn for the full ranges (share 1): only ended envs.
    assert cmd.range_scale.tolist() == pytest.approx([0.1, 0.1, 0.0, 0.0])
    assert cmd.full_range.tolist() == [True, True, True, False]
    d, _ = _target_offsets(cmd)
    assert d[:, :3, 1].abs().max() > 0.1 and (d[:, :3, 1].abs() <= 0.15 + 1e-6).all()   # y up to the full 0.15 m
    assert (d[:, 3, 1].abs() <= 1e-6).all()                        # env 3 still at scale 0
    # An episode on the full ranges, however many goals it reached, does not move its scale.
    cmd.metrics["pose_goals_reached"][:] = torch.tensor([5.0, 0.0, 5.0, 5.0])
    term(env, torch.tensor([True, True, True, True]))
    assert cmd.range_scale.tolist() == pytest.approx([0.1, 0.1, 0.0, 0.1])
    # Share 0 (the task's default) never draws one.
    env0 = make_env(small_task("Humanoid-Bimanual", 4), device="cpu", verbose=False)
    cmd0 = env0.command_manager.get("object_pose")
    cmd0.task[:] = 0
    env0.curriculum_manager.terms["repose_ranges"](env0, torch.ones(4, dtype=torch.bool))
    assert not cmd0.full_range.any()
    with pytest.raises(ConfigError, match="0 <= full_range_share <= 1"):
        make_env(small_task("Humanoid-Bimanual", 2, overrides=(
            "env.curriculum.repose_ranges.params.full_range_share=1.5",)), device="cpu", verbose=False)


def test_hands_reach_the_repose_contacts_and_the_robot_clears_the_table(bimanual_env):
    # The task is only learnable if each arm can put its hand on its contact point of the box at
    # rest (the first scene had the box 9 cm out of reach); checked by IK on the task's model.
    env = bimanual_env
    env.reset()
    mjm, cmd, obj = env.sim.mj_model, env.command_manager.terms["object_pose"], env.objects["object"]
    data = mujoco.MjData(mjm)
    data.qpos[:] = env.sim.qpos[0].numpy()
    mujoco.mj_forward(mjm, data)
    table, robot_bodies = mjm.geom("table").id, set(range(1, mjm.nbody)) - {mjm.body("object").id}
    touching = {mjm.geom(g).name for c in data.contact[:data.ncon] for g in (c.geom1, c.geom2)
                if {c.geom1, c.geom2} & {table} and mjm.geom_bodyid[g] in robot_bodies}
    assert not touching, f"robot geoms touch the table at the default pose: {touching}"
    contacts = obj.default_pos + quat_apply(obj.default_quat.expand(2, 4), cmd.local_contacts[0])  # repose, (2, 3)
    arms = arm_chains(env)
    names = [[mjm.joint(j).name for j in joints] for joints in arms]
    assert [len(n) for n in names] == [7, 7] and all(n.startswith("left_") for n in names[0]), names
    assert all(n.startswith("right_") for n in names[1]), names  # the waist is PD-held, not in the chain
    for e, joints in enumerate(arms):
        err = site_ik(mjm, data, env.robot.ee_site_ids[e], joints, contacts[e].numpy().astype(np.float64))
        assert err < 0.01, f"hand {e} stays {err:.3f} m from its contact point {contacts[e].tolist()}"


def test_scripted_squeeze_lifts_and_holds_the_box():
    # Repose is physically possible: squeeze 4 cm into the side faces, raise 15 cm, hold.
    hands = ScriptedHands("Humanoid-Bimanual")
    heights = {}
    for phase in hands.squeeze_lift(squeeze=0.04, lift=0.15):
        heights[phase] = float(hands.obj.pos_w[0, 2]) - hands.rest[2]
    assert abs(heights["approach"]) < 0.005, heights          # untouched before the squeeze
    # Lifted (3-8 cm over start-up friction draws: the soft PD lags the targets), then carried for
    # 1 s without sliding back (tests/test_sim.py measures the slip itself per friction cone).
    assert heights["lift"] > 0.025 and heights["hold"] > heights["lift"] - 0.01, heights
    assert hands.env.robot.ee_contact[0].all()


def test_the_stand_holds_the_pelvis_while_the_arms_reach_out():
    # Hands sent from the default pose to beside the box: the legs' and waist's damped PD keep the
    # pelvis within 1.5 cm and still within a second (at g1.yaml's explicit-Euler gains it
    # swung 3.3 cm, barely damped, moving every hand 5 cm off its target).
    from stand_sway import stand_sway

    out = stand_sway("Humanoid-Bimanual")
    assert np.abs(out["pelvis"][:, 0]).max() < 0.015, out["pelvis"][:, 0].max()
    assert out["pelvis"][-50:, 0].std() < 0.002 and np.abs(out["pitch"]).max() < 0.03
    assert out["hand_error"][-1].max() < 0.025, out["hand_error"][-1]



def test_the_stand_comes_to_rest_on_damped_arms_or_a_shorter_step():
    # At its default targets the stand of g1_arms keeps moving at the task's 5 ms step (its arms
    # are damped for the rotor alone); critically damped arms or a 2 ms step bring it to rest.
    from stand_sway import stand_rest

    ringing = stand_rest("Humanoid-Bimanual", seconds=3.0)
    damped = stand_rest("Humanoid-Bimanual", ("env.scene.robot=g1_arms_damped",), seconds=3.0)
    short = stand_rest("Humanoid-Bimanual", ("env.sim.dt=0.002",), seconds=3.0)
    assert ringing["dt"] == 0.005 and short["dt"] == 0.002
    assert ringing["arms"] > 0.05 and ringing["legs_waist"] > 0.02, ringing
    assert damped["arms"] < ringing["arms"] / 4 and damped["legs_waist"] < ringing["legs_waist"] / 4, damped
    assert short["arms"] < 1e-3 and short["legs_waist"] < 1e-3, short

def test_a_lift_on_the_hands_above_the_centre_of_mass_stays_level():
    # Two point grips let the box swing about the line through them. Squeezed 4 cm into the side
    # faces at the repose grip (4 cm above the centre) and lifted 12 cm by hand positions alone,
    # the box hangs level between both hands; gripped at the faces' centres it tips.
    contacts = ScriptedHands("Humanoid-Bimanual").env.command_manager.get("object_pose").params.repose_contacts
    assert contacts[0].origin[2] == contacts[1].origin[2] == 0.04
    lift, tilt, hands_on = lift_trial(0.04, wrists="free", squeeze=0.04)
    assert lift > 0.06 and tilt < 0.15 and all(hands_on), (lift, tilt, hands_on)
    lift, tilt, hands_on = lift_trial(0.0, wrists="free", squeeze=0.04)
    assert lift > 0.06 and tilt > 0.25, (lift, tilt, hands_on)


def test_site_ik_reaches_a_position_and_an_orientation():
    hands = ScriptedHands("Humanoid-Bimanual")
    mjm, data, site = hands.mjm, mujoco.MjData(hands.mjm), hands.env.robot.ee_site_ids[0]
    data.qpos[:] = hands.data.qpos
    mujoco.mj_kinematics(mjm, data)
    target = data.site_xpos[site] + np.array([0.0, 0.0, 0.08])
    turned = np.zeros(4)
    mujoco.mju_mulQuat(turned, np.array([np.cos(0.15), 0.0, np.sin(0.15), 0.0]), hands.start_quats[0])  # 0.3 rad about y
    err = site_ik(mjm, data, site, arm_chains(hands.env)[0], target, target_quat=turned)
    now = np.zeros(4)
    mujoco.mju_mat2Quat(now, data.site_xmat[site])
    assert err < 0.005 and 2 * np.arccos(min(1.0, abs(float(now @ turned)))) < 0.02


def test_site_ik_can_hold_the_turn_about_one_axis_only():
    # rot_axes=[y]: the hand turns as asked about world y only. The target also asks 0.3 rad
    # about x; with all three axes the IK follows that too, with y alone it leaves it.
    hands = ScriptedHands("Humanoid-Bimanual")
    mjm, site, chain = hands.mjm, hands.env.robot.ee_site_ids[0], arm_chains(hands.env)[0]
    about_x, about_y, turn, turned = np.zeros(4), np.zeros(4), np.zeros(4), np.zeros(4)
    mujoco.mju_axisAngle2Quat(about_x, np.array([1.0, 0.0, 0.0]), 0.3)
    mujoco.mju_axisAngle2Quat(about_y, np.array([0.0, 1.0, 0.0]), 0.3)
    mujoco.mju_mulQuat(turn, about_x, about_y)
    mujoco.mju_mulQuat(turned, turn, hands.start_quats[0])

    def left_to_turn(rot_axes):
        """World rotation vector from the solved hand frame to the target frame, and the IK's error."""
        data = mujoco.MjData(mjm)
        data.qpos[:] = hands.data.qpos
        mujoco.mj_kinematics(mjm, data)
        target = data.site_xpos[site] + np.array([0.0, 0.0, 0.08])
        err = site_ik(mjm, data, site, chain, target, target_quat=turned, rot_axes=rot_axes)
        now, now_inv, rest, rotvec = np.zeros(4), np.zeros(4), np.zeros(4), np.zeros(3)
        mujoco.mju_mat2Quat(now, data.site_xmat[site])
        mujoco.mju_negQuat(now_inv, now)
        mujoco.mju_mulQuat(rest, turned, now_inv)
        mujoco.mju_quat2Vel(rotvec, rest, 1.0)
        return rotvec, err

    y_only, err = left_to_turn(np.array([[0.0, 1.0, 0.0]]))
    assert err < 0.005 and abs(y_only[1]) < 0.02, y_only
    all_axes, err = left_to_turn(None)
    assert err < 0.005 and np.abs(all_axes).max() < 0.02, all_axes
    assert abs(y_only[0]) > 0.1, y_only


def test_scripted_twist_turns_the_box_on_the_table():
    # Reorient is physically possible from the command's own contact points (both 6.5 cm towards
    # the robot): press the side faces there, slide the left hand 12 cm towards the robot and the
    # right hand 12 cm away, let go. Friction turns the box the way the task asks (positive yaw),
    # in one stroke to within the task's rotation threshold (0.2 rad) of a hold's 45 degrees,
    # upright and on the table.
    hands = ScriptedHands("Humanoid-Bimanual")
    x_left, x_right = hands.env.command_manager.get("object_pose").local_contacts[1, :, 0].tolist()
    for dy, dx, steps in ((0.05, 0.0, 50), (-0.04, 0.0, 50), (-0.04, -0.12, 100), (0.06, -0.12, 50)):
        hands.move([[x_left + dx, 0.1 + dy, 0.0], [x_right - dx, -(0.1 + dy), 0.0]], steps)
    cmd = hands.env.command_manager.get("object_pose")
    assert float(yaw_from_quat(hands.obj.quat_w)[0]) > cmd.params.reorient_angle - cmd.params.rot_threshold
    assert float(mterms.object_tilt(hands.obj.quat_w)[0]) < 0.05
    assert abs(float(hands.obj.pos_w[0, 2]) - hands.rest[2]) < 0.01
    assert float((hands.obj.pos_w[0, :2] - torch.tensor(hands.rest[:2])).norm()) < 0.1


def test_reach_survey_reports_shares_and_rejects_unknown_terms(capsys):
    import bimanual_reach

    assert bimanual_reach.main(["--samples", "2"]) == 0
    out = capsys.readouterr().out
    assert "2 repose targets (training ranges): both contact points within 1 cm" in out
    # The rest floor over the whole bank, whose training ranges give about 0.185 m and 0.573 rad.
    rest = next(line for line in out.splitlines() if line.startswith("box left at rest"))
    pos, rot = float(rest.split("position error ")[1].split(" m")[0]), float(rest.split("rotation error ")[1].split(" rad")[0])
    assert 0.17 < pos < 0.20 and 0.54 < rot < 0.61, rest
    with pytest.raises(SystemExit):
        bimanual_reach.main(["--samples", "1", "--action", "legs"])
    assert "has no action term 'legs'; it has: arms" in capsys.readouterr().err


def test_error_axes_split_a_rotation_into_its_axis_components():
    from contact_explicit.utils.math import quat_from_rotvec, quat_to_rotvec

    # 0.3 rad about y, 0.5 rad about -x, and a turn past pi, which is the shorter one the other way.
    q = torch.stack([quat_from_euler_xyz(torch.tensor(0.0), torch.tensor(0.3), torch.tensor(0.0)),
                     quat_from_euler_xyz(torch.tensor(-0.5), torch.tensor(0.0), torch.tensor(0.0)),
                     quat_from_euler_xyz(torch.tensor(0.0), torch.tensor(0.0), torch.tensor(4.0)),
                     torch.tensor([1.0, 0.0, 0.0, 0.0])])
    expected = torch.tensor([[0.0, 0.3, 0.0], [-0.5, 0.0, 0.0], [0.0, 0.0, 4.0 - 2 * math.pi], [0.0, 0.0, 0.0]])
    assert torch.allclose(quat_to_rotvec(q), expected, atol=1e-5)
    # and back: the same rotations (as q or -q), identity included
    assert quat_angle_error(quat_from_rotvec(expected), q).max() < 1e-5


def test_rollout_analyses_refuse_a_rollout_no_longer_than_its_warm_up(capsys):
    import hand_sag
    import repose_error_axes

    for script in (repose_error_axes, hand_sag):
        with pytest.raises(SystemExit):
            script.main(["--checkpoint", "checkpoints/Humanoid-Bimanual.pt", "--steps", "40"])
        assert "--warmup_steps must be in [0, --steps=40), got 50" in capsys.readouterr().err


def test_error_axes_fit_gains_apart_from_a_constant_offset():
    from repose_error_axes import axis_fit

    # The box follows half of the x targets, all of y, none of z, and sits 3 cm low whatever the
    # target; steps with weight 0 (box on the table) follow nothing and must not count.
    g = torch.Generator().manual_seed(0)
    target = torch.rand(50, 8, 3, generator=g)               # one-sided, like the x and z ranges
    box = target * torch.tensor([0.5, 1.0, 0.0]) + torch.tensor([0.0, 0.0, -0.03])
    weight = (torch.arange(50)[:, None] % 2 == 0).float().expand(50, 8)
    box = torch.where(weight[..., None] > 0, box, torch.zeros_like(box))
    fit = axis_fit(box, [target], weight)
    assert torch.allclose(fit, torch.tensor([[0.0, 0.0, -0.03], [0.5, 1.0, 0.0]]), atol=1e-5), fit
    # Current and next target fitted together: the share that leans towards the next one.
    following = torch.rand(50, 8, 3, generator=g) - 0.5
    box = 0.01 + target * torch.tensor([0.6, 1.0, 0.0]) + following * torch.tensor([0.3, 0.0, 0.5])
    fit = axis_fit(box, [target, following], torch.ones(50, 8))
    assert torch.allclose(fit, torch.tensor([[0.01] * 3, [0.6, 1.0, 0.0], [0.3, 0.0, 0.5]]), atol=1e-4), fit


def test_reorient_hold_log_records_only_holds_seen_from_start_to_end():
    from reorient_turns import HoldLog, wrap

    assert torch.allclose(wrap(torch.tensor([3.5, -3.5, 0.2])), torch.tensor([3.5 - 2 * math.pi, 2 * math.pi - 3.5, 0.2]))
    log = HoldLog(num_envs=3, num_ee=2, device="cpu")
    dist = torch.tensor([[0.01, 0.02], [0.03, 0.04], [0.05, 0.06]])
    # Env 0 and 1 begin holds at offsets 0.1 / -0.5 rad, headings 0.0 / 1.0; env 2 never does.
    log.begin(torch.tensor([True, True, False]), torch.tensor([0.1, -0.5, 0.0]), torch.tensor([0.0, 1.0, 0.0]), dist)
    log.steps += 25
    # Env 1 is reset (its hold is dropped); env 0's and env 2's commands end, env 0's turn made.
    log.drop(torch.tensor([False, True, False]))
    log.end(torch.tensor([True, True, True]), torch.tensor([True, True, True]), torch.tensor([0.7, 2.0, 5.0]), dt=0.02)
    rows = log.table()
    assert rows.shape == (1, 6)
    assert torch.allclose(rows[0], torch.tensor([0.1, 1.0, 0.7, 0.5, 0.01, 0.02]))
    assert not log.open.any()


def test_reorient_turns_json_holds_the_printed_table(tmp_path, capsys):
    import reorient_turns

    out = tmp_path / "turns.json"
    # The task's checkpoint turns the box in nearly every hold (docs/results.md); 4 s give each env one or two.
    assert reorient_turns.main(["--task", "Humanoid-Bimanual", "--checkpoint", "checkpoints/Humanoid-Bimanual.pt",
                                "--num_envs", "4", "--steps", "200", "--device", "cpu", "--json", str(out)]) == 0
    result = json.loads(out.read_text())
    printed = next(line.split() for line in capsys.readouterr().out.splitlines() if line.strip().startswith("all "))
    assert result["all"]["holds"] == int(printed[1]) >= 2
    assert sum(b["holds"] for b in result["by_start_offset"]) == result["all"]["holds"]
    assert result["all"]["made_share"] > 0.5 and 20.0 < result["all"]["turn_deg"] < 70.0
    assert set(result["plan_deviation"]) == {"LH", "RH"}


def test_scripted_lift_report(capsys):
    import scripted_lift

    assert scripted_lift.main(["--lift", "0.15"]) == 0
    out = capsys.readouterr().out
    # Box at rest, target 0.15 m straight up in the rest orientation: 2 * (0.05 / (0.05 + 0.15) + 0.1 / 0.1).
    assert "pose reward per step with the box at rest 2.500" in out
    lift_row = next(line.split() for line in out.splitlines() if line.startswith("lift "))
    assert float(lift_row[1]) > 0.025 and lift_row[-2:] == ["[True,", "True]"]


def test_checkpoint_keeps_each_envs_curriculum_scale(tmp_path):
    # A resumed run continues the curriculum where it was, not from its start.
    from contact_explicit.rl.runner import Runner

    def env_and_runner(num_envs):
        task = small_task("Humanoid-Bimanual", num_envs)
        env = make_env(task, device="cpu", verbose=False)
        return env, Runner(env, task.agent, task.name, log_dir=None, device="cpu")

    env, runner = env_and_runner(2)
    env.command_manager.get("object_pose").set_range_scale(torch.tensor([0.4, 0.7]))
    env.common_step_counter = 480
    runner.save(str(tmp_path / "model.pt"))
    env2, runner2 = env_and_runner(2)
    cmd2 = env2.command_manager.get("object_pose")
    assert cmd2.range_scale.tolist() == [0.0, 0.0]          # a fresh run starts the curriculum at 0
    runner2.load(str(tmp_path / "model.pt"))
    assert cmd2.range_scale.tolist() == pytest.approx([0.4, 0.7]) and env2.common_step_counter == 480
    d, _ = _target_offsets(cmd2)
    assert d[:, 0, 1].abs().max() <= 0.4 * 0.15 + 1e-6 and d[:, 0, 1].abs().max() > 0.05
    # More envs than were saved: each draws one of the saved scales.
    env3, runner3 = env_and_runner(6)
    runner3.load(str(tmp_path / "model.pt"))
    scales = env3.command_manager.get("object_pose").range_scale
    assert all(s == pytest.approx(0.4) or s == pytest.approx(0.7) for s in scales.tolist())


def test_checkpoint_with_one_curriculum_scale_gives_it_to_every_env():
    # Checkpoints from before per-env scales saved a single one.
    env = make_env(small_task("Humanoid-Bimanual", 3), device="cpu", verbose=False)
    env.curriculum_manager.terms["repose_ranges"].load_state_dict({"range_scale": 0.3})
    assert env.command_manager.get("object_pose").range_scale.tolist() == pytest.approx([0.3] * 3)


def test_range_curriculum_rejects_bad_settings():
    with pytest.raises(ConfigError, match="command 'base_velocity' has no repose ranges to scale"):
        make_env(small_task("Quadruped-Velocity", 2, overrides=(
            "env.curriculum={ranges: {func: PoseRangeCurriculum, params: {command_name: base_velocity}}}",)),
            device="cpu", verbose=False)
    with pytest.raises(ConfigError, match="0 <= failure_goals <= success_goals"):
        make_env(small_task("Humanoid-Bimanual", 2, overrides=(
            "env.curriculum.repose_ranges.params.failure_goals=4",)), device="cpu", verbose=False)
    with pytest.raises(ConfigError, match="promote_share"):         # the former global rule's keys are gone
        make_env(small_task("Humanoid-Bimanual", 2, overrides=(
            "env.curriculum.repose_ranges.params.promote_share=0.5",)), device="cpu", verbose=False)


def test_video_markers_show_the_hands_goals_and_the_target_pose(bimanual_env):
    import play

    cmd = bimanual_env.command_manager.get("object_pose")
    markers = play.goal_markers(bimanual_env, 1)
    assert len(markers) == 5                      # p_1 and p_2 of both hands, and the target box
    target = markers[-1]
    assert np.allclose(target.half_extents, [0.1, 0.1, 0.115]) and np.allclose(target.pos, cmd.target_pos[1].numpy())
    assert np.allclose(target.quat, cmd.target_quat[1].numpy() / cmd.target_quat[1].norm().item())
    assert all(m.half_extents is None for m in markers[:-1])


def test_a_scripted_lift_reaches_the_curriculums_first_goals_but_not_the_full_ranges():
    # The curriculum's start pays the goal bonus for a lift that a script manages (squeeze at the
    # repose grip, lift, hold): at least the 3 goals per episode that widen the ranges, one per
    # hold command that ends with the box on target. The same lift against targets from the full
    # training ranges reaches fewer. The task's own thresholds; the open-loop script needs a firm
    # squeeze (6 cm) to keep the box's slow turn between the point grips within 0.2 rad (at 3 cm
    # it reaches no goal: 0.21 rad after 4 s).
    goals = {}
    for scale in (0.0, 1.0):
        hands = ScriptedHands("Humanoid-Bimanual-Repose")
        cmd = hands.env.command_manager.get("object_pose")
        assert float(cmd.range_scale) == 0.0               # the task's curriculum starts at 0
        cmd.set_range_scale(scale)
        cmd.reset(torch.ones(1, dtype=torch.bool))         # targets from the rescaled bank
        grip = cmd.params.repose_contacts[0].origin[2]
        for _ in hands.squeeze_lift(grip, squeeze=0.06, lift=0.12, steps=(60, 50, 100, 300)):
            pass
        goals[scale] = int(cmd.metrics["pose_goals_reached"][0])
        # Hold commands of 1-1.5 s: at most one goal per command.
        assert goals[scale] <= int(cmd.row[0]) - 1, (goals, int(cmd.row[0]))
    assert goals[1.0] < 3 <= goals[0.0], goals


def hands_on_object_env(task: str, num_envs: int, params: str):
    """A reset CPU env of ``task`` with the ResetHandsOnObject event (``params``, YAML flow
    mapping body), and its object command, object and arm action term."""
    torch.manual_seed(1)
    env = make_env(small_task(task, num_envs, (
        f"env.events.hands_on_object={{func: ResetHandsOnObject, mode: reset, params: {{{params}}}}}",)),
        device="cpu", verbose=False)
    env.reset()
    return env, env.command_manager.terms["object_pose"], env.objects["object"], env.action_manager.terms["arms"]


def test_reset_with_the_hands_on_the_object_holds_them_there():
    # A share of the resets start with both hands on their repose contact points, pressing, and
    # the arm targets hold them there against gravity: the envs drawn keep both hands on the box
    # for 50 steps of an action that keeps the target; the others start at the default pose.
    env, cmd, obj, arms = hands_on_object_env("Humanoid-Bimanual-Repose", 4, "fraction: 0.5")
    event = env.event_manager.terms["hands_on_object"]
    touching = obj.default_pos + quat_apply(obj.default_quat.expand(2, 4), cmd.local_contacts[0]) \
        - cmd.params.contact_offset * torch.tensor([[0.0, 1.0, 0.0], [0.0, -1.0, 0.0]])   # along the faces' normals
    at_grasp = (env.robot.ee_pos_w - touching).norm(dim=-1).amax(dim=1) < 0.01     # (num_envs,)
    at_default = (env.robot.joint_pos[:, arms.joint_ids] - arms.offset).abs().amax(dim=1) < 1e-6
    assert at_grasp.any() and at_default.any() and bool((at_grasp ^ at_default).all()), (at_grasp, at_default)
    assert torch.allclose(arms.target[at_grasp], event.grasp_target.expand(int(at_grasp.sum()), -1))
    assert torch.allclose(arms.target[at_default], arms.offset.expand(int(at_default.sum()), -1))
    # The last raw actions are the ones that keep the target (what the policy observes as its last action).
    hold = (arms.target - arms.offset) / arms.params.scale
    for raw in (env.action_manager.action, env.action_manager.prev_action):
        assert torch.allclose(raw[:, arms.action_slice], hold, atol=1e-6), raw
    assert bool(hold[at_grasp].abs().amax() > 0.1) and bool((hold[at_default] == 0).all()), hold
    for _ in range(50):
        env.step(hold)
    assert bool(env.robot.ee_contact[at_grasp].all()), env.robot.ee_contact
    assert not bool(env.robot.ee_contact[at_default].any()), env.robot.ee_contact
    lifted = env.robot.ee_pos_w[at_grasp, :, 2] - touching[:, 2]
    assert bool((lifted.abs() < 0.02).all()), lifted                  # no sag out of the grip


ARM_XML = """<mujoco><option timestep="0.002"/>
  <worldbody><body name="upper"><joint name="shoulder" axis="0 1 0" damping="0.5"/>
    <geom type="capsule" fromto="0 0 0 0.3 0 0" size="0.03" mass="1"/>
    <body name="fore" pos="0.3 0 0"><joint name="elbow" axis="0 1 0" damping="0.5"/>
      <geom type="capsule" fromto="0 0 0 0.25 0 0" size="0.03" mass="0.5"/>
      <body name="hand" pos="0.25 0 0"><geom type="sphere" size="0.04" mass="0.2"/><site name="palm"/></body>
    </body></body></worldbody>
  <actuator><position joint="shoulder" kp="20"/><position joint="elbow" kp="20"/></actuator></mujoco>"""


@pytest.mark.parametrize("load", [0.0, 3.0])
def test_gravity_held_targets_hold_the_arm_still_under_its_weight_and_a_load(load):
    # Plain MuJoCo, a soft two-link arm held out horizontally: driven to the targets, with a
    # downward force of `load` N on the hand (at the site, the hand's centre of mass), it stays
    # where it was; the targets that ignore the load let it sag by load * lever / kp.
    mjm = mujoco.MjModel.from_xml_string(ARM_XML)
    data = mujoco.MjData(mjm)
    site = mjm.site("palm").id
    force = np.array([0.0, 0.0, -load])
    targets = gravity_held_targets(mjm, data, [0, 1], [0, 1], [(site, force)])
    ignoring = gravity_held_targets(mjm, data, [0, 1], [0, 1])
    for ctrl, still in ((targets, True), (ignoring, load == 0.0)):
        mujoco.mj_resetData(mjm, data)
        data.ctrl[:] = ctrl
        for _ in range(3000):
            data.xfrc_applied[mjm.body("hand").id, :3] = force
            mujoco.mj_step(mjm, data)
        drift = np.abs(data.qpos).max()
        assert (drift < 2e-3) == still, (load, still, data.qpos)


def test_reset_with_the_object_lifted_between_the_hands_starts_holding_it():
    # lift: the drawn episodes start with the box 5 cm up between the squeezing hands, whose
    # targets also carry its weight, as repose episodes at their first hold command (not told to
    # let go by the approach). Kept at the grasp target the box stays off the table, and at the
    # curriculum's first stage (a target 5 cm up) the first hold command ends with a pose goal.
    env, cmd, obj, arms = hands_on_object_env("Humanoid-Bimanual", 2, "fraction: 1.0, lift: 0.05")
    assert cmd.task.tolist() == [0, 0] and cmd.row.tolist() == [1, 1], (cmd.task, cmd.row)
    assert bool(cmd.indicator.all()), cmd.indicator
    assert torch.allclose(obj.pos_w[:, 2], obj.default_pos[2] + 0.05)
    hold = (arms.target - arms.offset) / arms.params.scale
    in_air = []
    for _ in range(80):
        env.step(hold)
        in_air.append(~obj.supported & env.robot.ee_contact.all(dim=1))
    assert bool(torch.stack(in_air[5:]).all()), torch.stack(in_air).float().mean(0)
    assert bool((obj.pos_w[:, 2] > obj.default_pos[2] + 0.02).all()), obj.pos_w[:, 2]
    assert bool((cmd.metrics["pose_goals_reached"] >= 1).all()), cmd.metrics["pose_goals_reached"]


def test_reset_with_the_hands_on_the_object_rejects_bad_settings():
    with pytest.raises(ConfigError, match=r"fraction must be in \[0, 1\], got 1.5"):
        make_env(small_task("Humanoid-Bimanual-Repose", 2, (
            "env.events.hands_on_object={func: ResetHandsOnObject, mode: reset, params: {fraction: 1.5}}",)),
            device="cpu", verbose=False)
    with pytest.raises(ConfigError, match="unknown action term 'legs'; terms: arms"):
        make_env(small_task("Humanoid-Bimanual-Repose", 2, (
            "env.events.hands_on_object={func: ResetHandsOnObject, mode: reset, params: {action_name: legs}}",)),
            device="cpu", verbose=False)
    with pytest.raises(ConfigError, match="unknown action term 'legs'; terms: arms"):   # also while off
        make_env(small_task("Humanoid-Bimanual", 2, (
            "env.events.hands_on_object.params.action_name=legs",)), device="cpu", verbose=False)
    with pytest.raises(ConfigError, match=r"lift must be >= 0 \(m above the rest pose\), got -0.05"):
        make_env(small_task("Humanoid-Bimanual-Repose", 2, (
            "env.events.hands_on_object={func: ResetHandsOnObject, mode: reset, params: {lift: -0.05}}",)),
            device="cpu", verbose=False)
    with pytest.raises(ConfigError, match=r"start holding the object only as repose, and the tasks are \['reorient'\]"):
        make_env(small_task("Humanoid-Bimanual-Reorient", 2, (
            "env.events.hands_on_object={func: ResetHandsOnObject, mode: reset}",)), device="cpu", verbose=False)


def test_evaluation_reports_the_errors_each_goal_ends_with(bimanual_env):
    from contact_explicit.rl.evaluate import evaluate

    env = bimanual_env
    cmd = env.command_manager.get("object_pose")
    ends: dict[str, list[float]] = {"reorient": [], "repose": []}

    def check(step, evaluator):
        counted = cmd.goal_ended & (env.episode_length_buf >= evaluator.min_episode_steps)
        for t, task in enumerate(("repose", "reorient")):
            ends[task].extend(cmd.goal_end_rot_error[counted & (cmd.task == t)].tolist())

    # Short commands given up soon: flailing arms end a reorient hold every 0.3 s or so.
    saved = cmd.params.command_duration, cmd.params.max_overdue_s
    cmd.params.command_duration, cmd.params.max_overdue_s = (0.2, 0.2), 0.1
    try:
        torch.manual_seed(3)
        metrics = evaluate(env, FlailPolicy(env.num_actions), steps=200, warmup_steps=0, callback=check)
    finally:
        cmd.params.command_duration, cmd.params.max_overdue_s = saved
    every = torch.tensor(ends["reorient"] + ends["repose"], dtype=torch.float64)
    assert len(ends["reorient"]) >= 4, ends
    assert metrics["goal_ends"] == len(every)
    assert metrics["reorient/goal_ends"] == len(ends["reorient"])
    assert metrics["object_rot_error_at_goal_end"] == pytest.approx(float(every.mean()), abs=1e-6)
    assert metrics["object_rot_error_at_goal_end_se"] == pytest.approx(float(every.std() / math.sqrt(len(every))),
                                                                       abs=1e-6)
    # A turn given up ends far from its target: the end error is no all-steps mean in disguise.
    assert metrics["reorient/object_rot_error_at_goal_end"] > 0.2


def test_object_errors_are_per_step_means_over_the_episode(bimanual_env):
    env = bimanual_env
    cmd = env.command_manager.get("object_pose")
    torch.manual_seed(5)
    pos, rot, air = [], [], []
    # Under inference mode, as the evaluation that may have stepped this module's env before.
    with torch.inference_mode():
        env.reset()
        for k in range(12):
            # Each step is measured against the targets it acted on (a reached repose target moves on).
            target_pos, target_quat = cmd.target_pos.clone(), cmd.target_quat.clone()
            if k == 6:   # env 1's box is thrown up, off the table, for the rest of the episode
                cmd.object.sim.qvel[1, cmd.object._v + 2] = 3.0
            env.step(2.0 * torch.rand(env.num_envs, env.num_actions) - 1.0)
            pos.append((cmd.object.pos_w - target_pos).norm(dim=1))
            rot.append(quat_angle_error(cmd.object.quat_w, target_quat))
            air.append((~cmd.object.supported).float())
    assert (env.episode_length_buf == 12).all()                       # no env reset on the way
    metrics = cmd.episode_metrics()
    # After env.reset() every step is the policy's and is measured (a reset inside a step is not).
    pos, rot = torch.stack(pos), torch.stack(rot)
    assert torch.allclose(metrics["object_pos_error"], pos.mean(dim=0), atol=1e-6)
    assert torch.allclose(metrics["object_rot_error"], rot.mean(dim=0), atol=1e-6)
    air = torch.stack(air).mean(dim=0)
    assert torch.allclose(metrics["object_in_air"], air) and air[1] == 0.5 and air[0] == 0.0
    assert float(pos.std(dim=0).max()) > 1e-4                         # the arms moved the object


def test_the_bimanual_tasks_have_the_held_starts_off(bimanual_env):
    # The event is in the task config with fraction 0: every episode starts with its approach.
    env = bimanual_env
    assert env.event_manager.terms["hands_on_object"].params.fraction == 0.0
    env.reset()
    assert env.command_manager.terms["object_pose"].row.tolist() == [0, 0, 0, 0]


def test_held_lift_times_the_box_up_until_it_first_touches_down():
    from held_lift import time_up

    # (steps, num_envs): env 0 down at step 2, env 1 at step 1 (up again later: still 1), env 2 never.
    in_air = torch.tensor([[1, 1, 1], [1, 0, 1], [0, 1, 1]], dtype=torch.bool)
    assert time_up(in_air, 0.02).tolist() == pytest.approx([0.04, 0.02, 0.06])


def test_held_lift_scripted_hold_keeps_the_box_up_and_reports_its_reward_by_term(tmp_path):
    import held_lift

    out = tmp_path / "hold.json"
    assert held_lift.main(["--hold", "--num_envs", "2", "--steps", "30", "--json", str(out)]) == 0
    result = json.loads(out.read_text())
    assert result["checkpoint"] == "hold" and result["iteration"] is None and result["in_air_share"] == 1.0, result
    rates = result["reward_rate_by_term"]
    # Both hands hold the box 5 cm up at the first stage's target: hold pays ~2 per hand (alpha_hold 1,
    # hands on their points), the pose reward 2 x (c_pos / (eps_pos + dp) + c_rot / (eps_rot + dtheta))
    # is near its 4 at dp = dtheta = 0, and nothing reaches or detaches.
    assert rates["hold"] > 3.0 and rates["object_pose"] > 3.0 and rates["reach"] == 0.0 and rates["detach"] == 0.0, rates
    assert result["reward_rate"] == pytest.approx(sum(rates.values()))
    assert result["per_step"][0]["pos_error"] < 0.01 and result["per_step"][0]["rot_error"] < 0.05, result["per_step"][0]


def test_held_lift_records_the_checkpoints_training_iteration(tmp_path):
    import held_lift

    ckpt = "checkpoints/Humanoid-Bimanual-pmask-it1683.pt"
    out = tmp_path / "policy.json"
    assert held_lift.main(["--checkpoint", ckpt, "--num_envs", "2", "--steps", "3", "--json", str(out)]) == 0
    saved = torch.load(ckpt, map_location="cpu", weights_only=False)["iter"]
    assert saved > 0 and json.loads(out.read_text())["iteration"] == saved


def test_held_lift_noise_shakes_the_light_scripted_grip_loose(tmp_path):
    import held_lift

    out = tmp_path / "noisy.json"
    assert held_lift.main(["--hold", "--noise", "1.0", "--num_envs", "4", "--steps", "30", "--json", str(out)]) == 0
    result = json.loads(out.read_text())
    assert result["noise"] == 1.0 and result["in_air_share"] < 0.9, result


def test_hand_spread_names_a_bad_override(capsys):
    import hand_spread

    assert hand_spread.main(["--checkpoint", "checkpoints/Humanoid-Bimanual.pt", "env.rewards.hold.wieght=1.0"]) == 2
    assert "unknown config key" in capsys.readouterr().err


def test_hand_spread_quantiles_and_report(tmp_path):
    import hand_spread

    q = hand_spread.quantiles(torch.arange(101.0))
    assert q == pytest.approx({"q10": 10.0, "q50": 50.0, "q90": 90.0, "q99": 99.0})
    assert all(math.isnan(v) for v in hand_spread.quantiles(torch.zeros(0)).values())
    out = tmp_path / "spread.json"
    assert hand_spread.main(["--checkpoint", "checkpoints/Humanoid-Bimanual.pt", "--num_envs", "2", "--steps", "12",
                             "--skip", "2", "--lookback", "4", "--json", str(out)]) == 0
    r = json.loads(out.read_text())
    # The hands start in the air at the default pose, beside the pelvis and below the shoulders.
    assert r["hands_off_samples"] > 0 and 0.1 < r["hand_side_m"]["q50"] < 0.4 and 0.6 < r["hand_top_m"]["q50"] < 1.2, r
    assert r["base_back_m_min"] <= 0.0 and r["base_drop_m_min"] <= 0.0 and r["falls"] == 0, r
    assert r["hands_on_samples"] == 0 and r["press_down_n"]["q50"] is None, r   # not on the box yet (NaN is written as null)
    # Episodes that start with the hands on the box (repose, held at rest): every step counts.
    assert hand_spread.main(["--checkpoint", "checkpoints/Humanoid-Bimanual.pt", "--num_envs", "2", "--steps", "6",
                             "--skip", "0", "--lookback", "4", "--json", str(out),
                             "env.commands.object_pose.params.tasks=[repose]",
                             "env.events.hands_on_object.params.fraction=1.0"]) == 0
    r = json.loads(out.read_text())
    assert r["hands_on_samples"] > 0 and 0.0 <= r["press_down_n"]["q10"] <= r["press_down_n"]["q99"] < 500.0, r


def test_error_axes_put_a_yaw_target_on_the_vertical_axis(tmp_path):
    import repose_error_axes

    # Targets turned about the vertical only; the task's checkpoint keeps the box upright on the
    # table (it does not lift it, docs/results.md), so the error lies about the box's z axis.
    out = tmp_path / "axes.json"
    assert repose_error_axes.main(["--checkpoint", "checkpoints/Humanoid-Bimanual.pt", "--num_envs", "4", "--steps", "100",
                                   "--json", str(out),
                                   "env.commands.object_pose.params.rot_range={roll: [0.0, 0.0], pitch: [0.0, 0.0], yaw: [-0.6, 0.6]}"]) == 0
    r = json.loads(out.read_text())
    x, y, z = r["mean_abs_rotvec_xyz"]
    assert 0.1 < z < 0.6 and max(x, y) < z / 2, (x, y, z)
    # Yaw-only targets have no x or y component from rest, in the air or not.
    tx, ty, _ = r["mean_abs_target_rotvec_xyz_in_air"]
    assert max(tx, ty) < 1e-4 and len(r["tracking_gain_xyz_in_air"]) == 3, r


def test_contact_error_axes_measure_plays_contact_location_error(tmp_path):
    import contact_error_axes
    from contact_explicit.rl.evaluate import evaluate
    from contact_explicit.rl.runner import load_for_rollout

    # The reorienting checkpoint holds the box's faces in its turns. The hands' mean distances,
    # weighted by their measured steps, are evaluate()'s contact-location error of the same seeded
    # rollout (no episode ends in it); per hand |mean| <= rms per axis, as for any one set of vectors.
    out = tmp_path / "contact_axes.json"
    args = ["--checkpoint", "checkpoints/Humanoid-Bimanual.pt", "--num_envs", "4", "--steps", "150", "--tasks", "reorient"]
    assert contact_error_axes.main([*args, "--json", str(out)]) == 0
    hands = json.loads(out.read_text())["hands"]
    assert len(hands) == 2
    for name, h in hands.items():
        assert 0.1 < h["held_share"] <= 1.0, (name, h)
        assert all(abs(m) <= r + 1e-9 for m, r in zip(h["mean_xyz"], h["rms_xyz"])), (name, h)
    _, env, policy = load_for_rollout("Humanoid-Bimanual", ["env.commands.object_pose.params.tasks=[reorient]"],
                                      "checkpoints/Humanoid-Bimanual.pt", 4, "cpu", curricula=False)
    metrics = evaluate(env, policy, steps=150, warmup_steps=50)
    assert metrics["episodes"] == 0
    weighted = sum(h["held_share"] * h["mean_distance"] for h in hands.values()) / sum(h["held_share"] for h in hands.values())
    assert weighted == pytest.approx(metrics["contact_location_error"], rel=1e-4)


def test_repose_profile_splits_plays_pose_errors(tmp_path):
    import repose_profile

    # One target 5 cm straight up, which the hanging-grip policy lifts the box to within seconds,
    # so goals are reached inside the rollout. Each split's contributions sum to evaluate()'s mean
    # errors over the same measured steps; time under a goal never exceeds time in the episode, so
    # the time-since-goal shares lead the time-since-start ones bin by bin.
    out = tmp_path / "profile.json"
    assert repose_profile.main(["--checkpoint", "checkpoints/Humanoid-Bimanual-hang-gpu-it8357.pt", "--num_envs", "4",
                                "--steps", "200", "--seconds_bins", "5", "--json", str(out),
                                "cfg/recipes/g1_damped_arms.yaml", "env.commands.object_pose.params.repose_grip=hanging",
                                "env.commands.object_pose.params.pos_range={x: [0.0, 0.0], y: [0.0, 0.0], z: [0.05, 0.05]}",
                                "env.commands.object_pose.params.rot_range={roll: [0.0, 0.0], pitch: [0.0, 0.0], yaw: [0.0, 0.0]}"]) == 0
    r = json.loads(out.read_text())
    for key in ("goal", "since_goal", "since_start", "first_lift", "episode_goals"):
        assert sum(b["share"] for b in r[key]) == pytest.approx(1.0)
        assert sum(b["pos_contribution"] for b in r[key]) == pytest.approx(r["object_pos_error"], rel=1e-9)
        assert sum(b["rot_contribution"] for b in r[key]) == pytest.approx(r["object_rot_error"], rel=1e-9)
    assert any(b["bin"] >= 1 for b in r["goal"]), r["goal"]          # goals were reached
    for b in r["goal"]:   # shares of steps
        assert 0.0 <= b["within_pos_threshold"] <= 1.0 and 0.0 <= b["within_rot_threshold"] <= 1.0, b
    # At the first target straight up, the box at rest is 5 cm below it: outside the position
    # threshold until lifted, inside the rotation threshold (no turn asked) nearly throughout.
    first = r["goal"][0]
    assert first["within_rot_threshold"] > first["within_pos_threshold"], first
    cumulative = {key: torch.cumsum(torch.tensor([sum(b["share"] for b in r[key] if b["bin"] == i) for i in range(5)]), 0)
                  for key in ("since_goal", "since_start")}
    assert bool((cumulative["since_goal"] >= cumulative["since_start"] - 1e-12).all()), cumulative
    assert cumulative["since_goal"][0] > cumulative["since_start"][0]     # a goal reached restarts its clock
    # Every env's episode is counted once by its first lift (none ends inside 200 steps of a 20 s
    # episode unless the box falls, which starts another); this policy lifts the box within the
    # 5 s bins, and the steps before the lift sit in the bins of the seconds since the start.
    assert sum(b["episodes"] for b in r["first_lift"]) >= 4, r["first_lift"]
    lifted = [b for b in r["first_lift"] if b["bin"] < 5]
    assert lifted and all(b["in_air"] > 0 for b in lifted), r["first_lift"]
    # The same episodes by the goals they reached: none ended inside the rollout, so all sit in the
    # last bin, "still running" (repose_profile.MAX_GOAL_BIN).
    assert [b["bin"] for b in r["episode_goals"]] == [repose_profile.MAX_GOAL_BIN], r["episode_goals"]
    assert r["episode_goals"][0]["episodes"] == sum(b["episodes"] for b in r["first_lift"])
    # The hands start off the box and close on their contact points within the first seconds
    # (the first second is play.py's warm-up, not measured).
    by_second = {b["bin"]: b["hand_to_contact"] for b in r["since_start"]}
    assert by_second[1] > 3 * by_second[3] and by_second[3] < 0.06, by_second


def _pitch_quat(angle: float, axis: int = 1) -> torch.Tensor:
    """Unit quaternion (w first), a turn of ``angle`` about world axis ``axis`` (0 x, 1 y, 2 z), (4,)."""
    q = torch.zeros(4)
    q[0], q[1 + axis] = math.cos(angle / 2), math.sin(angle / 2)
    return q


def test_a_hanging_grip_holds_where_the_target_hangs_the_box_below_its_grip_axis():
    torch.manual_seed(0)
    env = make_env(small_task("Humanoid-Bimanual", 3, ("env.commands.object_pose.params.repose_grip=hanging",)),
                   device="cpu", verbose=False)
    env.reset()
    cmd, obj = env.command_manager.get("object_pose"), env.objects["object"]
    cmd.task.copy_(torch.tensor([0, 0, 1]))                                  # repose, repose, reorient
    # Env 0: pitched 0.3 about y (the grip axis), then rolled 0.4 about x; env 1: yawed 0.5 after
    # the same pitch (a turn about the vertical leaves the hanging grip alone), then level.
    pitch, roll, yaw = _pitch_quat(0.3, 1), _pitch_quat(0.4, 0), _pitch_quat(0.5, 2)
    cmd.target_quat[0], cmd.next_target_quat[0] = pitch, roll
    cmd.target_quat[1], cmd.next_target_quat[1] = quat_mul(yaw[None], pitch[None])[0], torch.tensor([1.0, 0, 0, 0])
    cmd.refresh()
    local = quat_apply(quat_conjugate(obj.quat_w)[:, None].expand(-1, 2, -1), cmd.location - obj.pos_w[:, None])
    next_local = quat_apply(quat_conjugate(obj.quat_w)[:, None].expand(-1, 2, -1), cmd.next_location - obj.pos_w[:, None])
    # By hand: up in the frame of a box pitched by 0.3 about y is (-sin 0.3, 0, cos 0.3), so the
    # 4 cm grip turns to (-0.04 sin 0.3, +-y, 0.04 cos 0.3); y = half width + contact offset + hand radius.
    y = 0.1 + 0.005 + 0.035
    hung = torch.tensor([[-0.04 * math.sin(0.3), y, 0.04 * math.cos(0.3)], [-0.04 * math.sin(0.3), -y, 0.04 * math.cos(0.3)]])
    rest = cmd.local_contacts[0]
    assert torch.allclose(rest, torch.tensor([[0.0, y, 0.04], [0.0, -y, 0.04]]), atol=1e-4)
    assert torch.allclose(local[0], hung, atol=6e-4) and torch.allclose(local[1], hung, atol=6e-4)
    # A roll tilts the grip axis but leaves the centre below it: the rest grip, as for a level target.
    assert torch.allclose(next_local[0], rest, atol=6e-4) and torch.allclose(next_local[1], rest, atol=6e-4)
    # Reorient keeps its own points, the next hold's equal to the current's.
    assert torch.allclose(local[2], next_local[2]) and not torch.allclose(local[2], hung, atol=1e-2)
    assert cmd.hanging_angle(torch.stack([pitch, roll]))[0].item() == pytest.approx(-0.3, abs=1e-5)


def test_a_box_pitched_about_its_grip_axis_stays_pitched_only_in_a_hanging_grip():
    # Plain MuJoCo on the task's model: squeezed 10 cm up with the box pitched 0.3 rad about the line
    # through both grips, the arms' targets fixed, for 1.5 s. At the task's grip the centre of mass
    # swings back below the grip (torsional friction 0.005 m cannot hold it); at the hanging grip it
    # already hangs there, so the box stays at its pitch.
    from grip_pitch import PitchedHold

    hold = PitchedHold("Humanoid-Bimanual", ["cfg/recipes/g1_damped_arms.yaml"])
    fixed, up_fixed, dim = hold(0.3, torsional=0.005, hanging=False, seconds=1.5)
    hanging, up_hanging, _ = hold(0.3, torsional=0.005, hanging=True, seconds=1.5)
    assert dim == 4                                                     # torsional friction acts
    assert up_fixed > 0.05 and up_hanging > 0.05                        # held up either way
    assert abs(fixed) < 0.05, fixed
    assert abs(hanging - 0.3) < 0.03, hanging


def test_a_hanging_grip_needs_two_opposite_rays_off_the_centre():
    with pytest.raises(ConfigError, match=r"'hanging' needs both repose rays on one line off the object's centre"):
        make_env(small_task("Humanoid-Bimanual", 1, (
            "env.commands.object_pose.params.repose_grip=hanging",
            "env.commands.object_pose.params.repose_contacts=[{origin: [0, 0, 0], direction: [0, 1, 0]}, "
            "{origin: [0, 0, 0], direction: [0, -1, 0]}]")), device="cpu", verbose=False)
    with pytest.raises(ConfigError, match=r"'hanging' needs two repose contact rays in opposite directions"):
        make_env(small_task("Humanoid-Bimanual", 1, (
            "env.commands.object_pose.params.repose_grip=hanging",
            "env.commands.object_pose.params.repose_contacts=[{origin: [0, 0, 0.04], direction: [0, 1, 0]}, "
            "{origin: [0, 0, 0.04], direction: [1, 0, 0]}]")), device="cpu", verbose=False)
    with pytest.raises(ConfigError, match=r"repose_grip: invalid value 'hung'; valid: 'fixed', 'hanging'"):
        make_env(small_task("Humanoid-Bimanual", 1, ("env.commands.object_pose.params.repose_grip=hung",)),
                 device="cpu", verbose=False)


def test_palm_friction_recipe_sets_the_torsional_friction_of_hand_object_contacts_only():
    from contact_explicit.tasks import load_task

    # The recipe changes the object's friction and nothing else of it; the contact priorities then
    # give a hand touching the box the box's torsional 0.02 m, and the box on the table the table's.
    task = load_task("Humanoid-Bimanual", ["env.num_envs=1", "cfg/recipes/palm_friction.yaml"])
    obj = task.env.scene.objects["object"]
    assert (obj.shape, obj.size, obj.mass) == ("cuboid", [0.2, 0.2, 0.23], 0.6)
    assert obj.friction == [2.0, 0.02, 0.0001]
    m = build_scene(task.env.scene).model
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    box, table, hand = m.geom("object").id, m.geom("table").id, m.geom("left_hand").id
    under = [c for c in d.contact[:d.ncon] if {c.geom1, c.geom2} == {box, table}]
    assert under and all(c.friction[2] == pytest.approx(0.005) for c in under)
    # The box lifted off the table, its -y face 3 mm into the left hand (which lies on the +y side).
    qadr = m.jnt_qposadr[m.joint("object").id]
    radius, half_width = m.geom_size[hand, 0], obj.size[1] / 2
    d.qpos[qadr:qadr + 3] = d.geom_xpos[hand] - np.array([0.0, radius + half_width - 0.003, 0.0])
    mujoco.mj_forward(m, d)
    held = [c for c in d.contact[:d.ncon] if {c.geom1, c.geom2} == {box, hand}]
    assert held and all(c.friction[0] == pytest.approx(2.0) and c.friction[2] == pytest.approx(0.02) for c in held)


def test_reachability_split_by_ik_error_classes():
    from repose_reachability import IK_EDGES, split_targets

    # Four targets: two within 1 cm, one at 2 cm, one at 10 cm; steps and summed errors by hand.
    ik = np.array([0.0, 0.005, 0.02, 0.10])
    sums = np.array([[10.0, 1.0, 2.0], [30.0, 1.0, 4.0], [20.0, 2.0, 2.0], [40.0, 8.0, 4.0]])
    rows = split_targets(ik, sums, np.array([True, False, True, False]), IK_EDGES, "ik")
    assert [r["targets"] for r in rows] == [2, 1, 1]
    assert [r["step_share"] for r in rows] == pytest.approx([0.4, 0.2, 0.4])
    assert [r["pos_error"] for r in rows] == pytest.approx([0.05, 0.1, 0.2])
    assert [r["rot_error"] for r in rows] == pytest.approx([0.15, 0.1, 0.1])
    assert [r["reached_share"] for r in rows] == pytest.approx([0.5, 1.0, 0.0])


def test_reachability_split_by_component_takes_thirds_by_size():
    from repose_reachability import COMPONENTS, split_by_component

    # Six targets: forward offsets 0.01-0.06 m (sizes), the rest zero but the y rotations, whose
    # sizes order them the other way round; the two largest forward offsets are the missed ones.
    components = np.zeros((6, len(COMPONENTS)))
    components[:, 0] = [0.01, 0.02, 0.03, 0.04, 0.05, 0.06]
    components[:, 4] = [0.6, -0.5, 0.4, -0.3, 0.2, -0.1]
    sums = np.array([[10.0, 0.1 * k, 0.2 * k] for k in range(1, 7)]) * np.array([1.0, 10.0, 10.0])
    reached = np.array([True, True, True, True, False, False])
    split = split_by_component(components, sums, reached)
    forward, turn = split["offset_x"], split["rotvec_y"]
    assert [r["targets"] for r in forward] == [2, 2, 2] and [r["targets"] for r in turn] == [2, 2, 2]
    assert [r["reached_share"] for r in forward] == pytest.approx([1.0, 1.0, 0.0])
    assert [r["reached_share"] for r in turn] == pytest.approx([0.0, 1.0, 1.0])
    assert [r["pos_error"] for r in forward] == pytest.approx([0.15, 0.35, 0.55])
    assert sum(r["step_share"] for r in forward) == pytest.approx(1.0)


def test_reachability_splits_plays_pose_error_over_targets(tmp_path):
    import repose_reachability

    # Level targets 5 cm straight up, which the hanging-grip policy reaches within seconds and the
    # arms reach by IK: every target in the first class, goals reached, and the targets' measured
    # steps and errors add up to evaluate()'s step-mean errors over the same steps.
    out = tmp_path / "reach.json"
    assert repose_reachability.main(["--checkpoint", "checkpoints/Humanoid-Bimanual-hang-gpu-it8357.pt", "--num_envs", "4",
                                     "--steps", "200", "--json", str(out),
                                     "cfg/recipes/g1_damped_arms.yaml", "env.commands.object_pose.params.repose_grip=hanging",
                                     "env.commands.object_pose.params.pos_range={x: [0.0, 0.0], y: [0.0, 0.0], z: [0.05, 0.05]}",
                                     "env.commands.object_pose.params.rot_range={roll: [0.0, 0.0], pitch: [0.0, 0.0], yaw: [0.0, 0.0]}"]) == 0
    r = json.loads(out.read_text())
    first, *rest = r["by_ik_error"]
    assert first["targets"] > 4 and first["step_share"] == pytest.approx(1.0) and all(c["targets"] == 0 for c in rest), r
    assert 0.0 < first["reached_share"] < 1.0, first      # goals reached; each env's last target still held
    assert first["pos_error"] == pytest.approx(r["object_pos_error"], rel=1e-6)
    assert first["rot_error"] == pytest.approx(r["object_rot_error"], rel=1e-6)
    # By component, over the targets whose end was seen: each env's last target, still held at the
    # rollout's end, is left out (4 of them), and no episode ends inside 200 steps, so every target
    # left was reached. The targets lie 5 cm straight up, level: offset z is 0.05 in every class
    # that holds any, the turns are all near zero.
    groups = r["by_target_component"]
    assert "first" in groups and set(groups) <= {"first", "later"}
    seen = sum(c["targets"] for g in groups.values() for c in g["offset_z"])
    assert seen == first["targets"] - 4 and seen >= 2, groups
    for group in groups.values():
        assert all(c["reached_share"] == 1.0 for c in group["offset_x"] if c["targets"]), group["offset_x"]
        assert all(c["size_from"] == pytest.approx(0.05) for c in group["offset_z"][1:] if c["targets"]), group["offset_z"]
        assert all(c["size_to"] < 1e-3 for c in group["rotvec_y"][:2]), group["rotvec_y"]


def test_hand_sag_finds_the_held_box_below_the_arms_targets(tmp_path):
    import hand_sag

    # Box squeezed between the hands 5 cm up from the first step. Gravity compensation holds the
    # arms' own weight, not the box's, so on the soft arm PD the hands settle below where the
    # joint targets would put rigid arms: the targets' midpoint is above the hands'.
    out = tmp_path / "sag.json"
    assert hand_sag.main(["--checkpoint", "checkpoints/Humanoid-Bimanual-palm-fixed-gpu-it8746.pt", "--num_envs", "2",
                          "--steps", "100", "--every", "10", "--json", str(out),
                          "cfg/recipes/g1_damped_arms.yaml", "cfg/recipes/palm_friction.yaml",
                          "env.events.hands_on_object.params.fraction=1.0"]) == 0
    r = json.loads(out.read_text())
    assert r["samples"] > 0 and r["targets_minus_hands_xyz_m"][2] > 0.01, r
    assert 0.0 < r["hands_distance_m"] < 0.5 and len(r["hands_gain_xyz"]) == 3, r


def test_goal_gain_scales_the_told_goal_and_keeps_its_axes(monkeypatch):
    import goal_gain

    from contact_explicit.utils.config import resolve_callable

    # The observation function play.py's override names resolves from the repo root.
    assert resolve_callable("benchmarks.goal_gain:scaled_goal_delta", "test").__name__ == "scaled_goal_delta"
    # Two envs: a 0.3 rad turn about x and a 1.2 rad one about a tilted axis given as -q.
    axis = torch.tensor([0.0, 0.6, 0.8])
    q = torch.stack([torch.tensor([math.cos(0.15), math.sin(0.15), 0.0, 0.0]),
                     -torch.cat([torch.tensor([math.cos(0.6)]), axis * math.sin(0.6)])])
    delta = torch.cat([torch.tensor([[0.1, -0.2, 0.05], [0.0, 0.03, 0.2]]), q,
                       torch.tensor([[0.02, 0.0, 0.0], [0.0, 0.0, -0.1]]), q], dim=1)          # (2, 14)
    monkeypatch.setattr(goal_gain, "object_goal_delta", lambda env, name: delta.clone())
    same = goal_gain.scaled_goal_delta(None, "object_pose")
    assert torch.allclose(same[:, :3], delta[:, :3]) and torch.allclose(same[:, 7:10], delta[:, 7:10])
    assert quat_angle_error(same[:, 3:7], q).max() < 1e-5
    out = goal_gain.scaled_goal_delta(None, "object_pose", pos_gain=1.5, rot_gain=2.0)
    assert torch.allclose(out[:, :3], 1.5 * delta[:, :3]) and torch.allclose(out[:, 7:10], 1.5 * delta[:, 7:10])
    identity = torch.tensor([[1.0, 0.0, 0.0, 0.0]]).expand(2, 4)
    for start in (3, 10):
        angle = quat_angle_error(out[:, start:start + 4], identity)
        assert torch.allclose(angle, torch.tensor([0.6, 2.4]), atol=1e-5), angle
        assert torch.allclose(out[1, start + 1:start + 4] / out[1, start + 1:start + 4].norm(), axis, atol=1e-6)
    # Past a half turn the angle is capped there.
    capped = goal_gain.scale_rotation(q[1:], 4.0)
    assert quat_angle_error(capped, identity[:1]).item() == pytest.approx(math.pi, abs=1e-5)


def test_goal_gain_per_axis_scales_each_component(monkeypatch):
    import goal_gain

    # A 1.2 rad turn about (0, 0.6, 0.8): rotation vector (0, 0.72, 0.96); twice about y only gives
    # (0, 1.44, 0.96), whatever the quaternion's sign.
    axis = torch.tensor([0.0, 0.6, 0.8])
    q = torch.cat([torch.tensor([math.cos(0.6)]), axis * math.sin(0.6)])[None]
    expected = torch.tensor([0.0, 1.44, 0.96])
    for sign in (1.0, -1.0):
        out = goal_gain.scale_rotation(sign * q, [1.0, 2.0, 1.0])
        angle = 2.0 * torch.atan2(out[0, 1:].norm(), out[0, 0])
        assert angle.item() == pytest.approx(expected.norm().item(), abs=1e-5)
        assert torch.allclose(out[0, 1:] / out[0, 1:].norm(), expected / expected.norm(), atol=1e-6)
    # Twice as far forward only: x of both targets' offsets doubled, the rest as told.
    delta = torch.cat([torch.tensor([[0.1, -0.2, 0.05]]), q, torch.tensor([[0.02, 0.04, -0.1]]), q], dim=1)
    monkeypatch.setattr(goal_gain, "object_goal_delta", lambda env, name: delta.clone())
    out = goal_gain.scaled_goal_delta(None, "object_pose", pos_gain=[2.0, 1.0, 1.0])
    assert torch.allclose(out[0, :3], torch.tensor([0.2, -0.2, 0.05]))
    assert torch.allclose(out[0, 7:10], torch.tensor([0.04, 0.04, -0.1]))
    assert torch.allclose(out[:, 3:7], q, atol=1e-6) and torch.allclose(out[:, 10:14], q, atol=1e-6)
    with pytest.raises(ValueError, match=r"one number or three .*\[1\.0, 2\.0\]"):
        goal_gain.scaled_goal_delta(None, "object_pose", pos_gain=[1.0, 2.0])


def test_displaced_starts_shift_a_share_of_the_boxes_and_leave_held_starts_alone():
    torch.manual_seed(0)
    env = make_env(small_task("Humanoid-Bimanual", 64, overrides=(
        "cfg/recipes/displaced_starts.yaml", "env.events.object_displaced.params.fraction=0.5",
        "env.events.hands_on_object.params.fraction=0.25")), device="cpu", verbose=False)
    env.reset()
    obj = env.objects["object"]
    offset = obj.pos_w - obj.default_pos                                   # (64, 3)
    turn = yaw_from_quat(quat_mul(quat_conjugate(obj.default_quat).expand(64, 4), obj.quat_w))
    held = offset[:, 2] > 0.04                                             # squeezed 5 cm up
    moved = ~held & ((offset[:, :2].abs() > 1e-4).any(dim=1) | (turn.abs() > 1e-4))
    # Held starts (arms posed on the box by IK) place the box themselves, straight above its rest
    # pose, after the displacement: every env whose arms start posed has its box up.
    arms_posed = (env.robot.joint_pos - env.robot.default_joint_pos).abs().max(dim=1).values > 0.05
    assert 4 <= int(arms_posed.sum()) <= 28 and bool((held == arms_posed).all()), (arms_posed, held)
    assert offset[held, :2].abs().max() < 1e-5 and turn[held].abs().max() < 1e-4
    # About half of the others start shifted and turned on the table within the recipe's ranges.
    assert 10 <= int(moved.sum()) <= 40, moved.sum()
    assert bool((offset[moved, 0].abs() <= 0.05 + 1e-6).all() and (offset[moved, 1].abs() <= 0.08 + 1e-6).all())
    assert turn[moved].abs().max() <= 0.5 + 1e-4 and offset[~held, 2].abs().max() < 1e-5
    rest = ~held & ~moved
    assert int(rest.sum()) >= 10
    with pytest.raises(ConfigError, match=r"fraction must be in \[0, 1\], got 1.5"):
        from contact_explicit.mdp.events import reset_object_pose_uniform
        reset_object_pose_uniform(env, torch.ones(64, dtype=torch.bool), {}, fraction=1.5)
