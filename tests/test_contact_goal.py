"""Contact-goal command: phases, plan generation, gait validation, rewards and contact detection."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest
import torch

from contact_explicit.mdp import contact as cterms
from contact_explicit.mdp.commands import (
    GaitTable,
    contact_phases,
    foothold_positions,
    landing_offsets,
    load_gaits,
    longest_stance,
    validate_gait,
)
from contact_explicit.rl.runner import make_env
from contact_explicit.sim import SceneCfg, SimCfg, Simulation, build_scene
from contact_explicit.sim.articulation import Articulation
from contact_explicit.sim.scene import BoxCfg, TerrainCfg
from contact_explicit.utils.config import ConfigError
from tests.conftest import FlailPolicy, small_task, train_and_play

# (I_1, s, delta) -> phase
PHASE_CASES = [
    (1, 0.30, 0.1, "hold"), (1, 0.05, 0.1, "hold"), (1, -0.2, 0.1, "hold"),
    (0, 0.30, 0.1, "detach"), (0, 0.11, 0.1, "detach"),
    (0, 0.10, 0.1, "reach"), (0, 0.02, 0.1, "reach"), (0, -0.1, 0.1, "reach"),
    (0, 0.25, 0.3, "reach"),
]


@pytest.mark.parametrize("indicator,s,delta,expected", PHASE_CASES)
def test_phase_logic(indicator, s, delta, expected):
    phases = contact_phases(torch.tensor([[bool(indicator)]]), torch.tensor([s]), delta)
    assert [k for k, v in phases.items() if v.item()] == [expected]


def test_gait_library_and_bad_gaits():
    gaits = load_gaits()
    assert set(gaits) == {"trot", "pace", "bound", "jump", "crawl"}
    assert gaits["crawl"].shape == (4, 4) and (gaits["crawl"].sum(1) == 3).all()
    with pytest.raises(ConfigError, match=r"gait 'hop': row 1 \[1, 0, 1\] has 3 entries, expected 4"):
        validate_gait("hop", [[1, 1, 1, 1], [1, 0, 1]])
    with pytest.raises(ConfigError, match=r"must hold only 0 and 1"):
        validate_gait("hop", [[1, 2, 1, 1], [0, 0, 0, 0]])
    with pytest.raises(ConfigError, match="end-effector 2 never lifts"):
        validate_gait("hop", [[1, 0, 1, 1], [0, 1, 1, 0]])
    with pytest.raises(ConfigError, match=r"unknown gait 'gallop'; valid: trot, pace, bound, jump, crawl"):
        GaitTable.build(["trot", "gallop"], 4, "cpu")
    with pytest.raises(ConfigError, match="rows of width 4, but the robot has 2 end-effectors"):
        GaitTable.build(["trot"], 2, "cpu")
    with pytest.raises(ConfigError, match="unknown gait 'galop'"):
        make_env(small_task("Quadruped-MultiGait", 2, ("env.commands.contact_goal.params.gaits=[trot, galop]",)),
                 device="cpu", verbose=False)


def test_landing_offsets_point_to_the_stance_start():
    crawl = np.array(load_gaits()["crawl"])
    land = landing_offsets(crawl)
    # Row 0 is [1, 1, 0, 1] (FL, FR, RL, RR): FL landed at row -2 (after its swing in row 1 of the
    # previous cycle), FR lands at row 0 itself, RL swings towards row 1, RR landed at row -1.
    assert land[0].tolist() == [-2, 0, 1, -1]
    for k in range(4):
        for e in range(4):
            target = (k + land[k, e]) % 4
            assert crawl[target, e] == 1 and crawl[(target - 1) % 4, e] == 0


def test_longest_stance_of_each_gait():
    gaits = load_gaits()
    assert {n: longest_stance(t) for n, t in gaits.items()} == {"trot": 1, "pace": 1, "bound": 1, "jump": 1, "crawl": 3}
    assert longest_stance(np.array([[1, 0], [1, 1], [0, 1], [1, 1]])) == 3   # foot 0 stands rows 3, 0 and 1 (cyclic)
    assert GaitTable.build(["crawl", "trot"], 4, "cpu").stance_rows.tolist() == [3, 1]


def test_max_stance_turn_scales_each_gaits_yaw_rates():
    # Command time 0.35 s: a 0.5 rad stance turn allows 0.5 / 0.35 = 1.43 rad/s for trot (1-row
    # stances; pi rad/s scaled by 0.455) and 0.48 rad/s for crawl (3 rows; scaled by 0.152).
    torch.manual_seed(4)
    env = make_env(small_task("Quadruped-MultiGait", 400, ("env.commands.contact_goal.params.gaits=[trot, crawl]",
                                                           "env.commands.contact_goal.params.curved_fraction=1.0",
                                                           "env.commands.contact_goal.params.max_stance_turn=0.5")),
                   device="cpu", verbose=False)
    g = env.command_manager.get("contact_goal")
    for gait, bound in ((0, 0.5 / 0.35), (1, 0.5 / 1.05)):
        rates = g.yaw_rate[g.gait == gait].abs()
        assert rates.max() <= bound + 1e-6 and rates.max() > 0.9 * bound, (gait, float(rates.max()))
    with pytest.raises(ConfigError, match=r"max_stance_turn must be > 0 \(rad\) or null, got -0.1"):
        make_env(small_task("Quadruped-MultiGait", 2, ("env.commands.contact_goal.params.max_stance_turn=-0.1",)),
                 device="cpu", verbose=False)


def test_min_lateral_gap_moves_close_pairs_apart_and_leaves_the_others():
    # Same seed, same draws: with a 0.1 m bound only the pairs drawn closer than 0.1 m change,
    # each foot of such a pair by half the shortfall, so the pair's midpoint stays.
    def plan(*extra):
        torch.manual_seed(5)
        env = make_env(small_task("Quadruped-MultiGait", 64, extra), device="cpu", verbose=False)
        return env.command_manager.get("contact_goal")

    free, bound = plan(), plan("env.commands.contact_goal.params.min_lateral_gap=0.1")
    y0, y1 = free.foot_local[..., 1], bound.foot_local[..., 1]
    gaps0 = torch.stack([y0[:, 0] - y0[:, 1], y0[:, 2] - y0[:, 3]], dim=1)   # (envs, pairs): FL-FR, RL-RR
    gaps1 = torch.stack([y1[:, 0] - y1[:, 1], y1[:, 2] - y1[:, 3]], dim=1)
    close = gaps0 < 0.1
    assert close.any() and (~close).any() and (gaps0 < 0).any()   # the draw holds all three cases
    assert (gaps1 >= 0.1 - 1e-6).all()
    torch.testing.assert_close(gaps1[close], torch.full_like(gaps1[close], 0.1))
    torch.testing.assert_close(gaps1[~close], gaps0[~close])
    torch.testing.assert_close(y1[:, [0, 2]] + y1[:, [1, 3]], y0[:, [0, 2]] + y0[:, [1, 3]])   # midpoints
    torch.testing.assert_close(bound.offsets[..., 0], free.offsets[..., 0])   # longitudinal untouched
    torch.testing.assert_close(bound.pair_gaps(), gaps1)
    with pytest.raises(ConfigError, match=r"min_lateral_gap needs a left and a right end-effector in every pair"):
        make_env(small_task("Quadruped-MultiGait", 2, ("env.commands.contact_goal.params.min_lateral_gap=0.1",
                                                       "env.commands.contact_goal.params.foot_side=[1,1,-1,-1]")),
                 device="cpu", verbose=False)
    with pytest.raises(ConfigError, match=r"min_lateral_gap must be >= 0 \(m\) or null, got -0.1"):
        make_env(small_task("Quadruped-MultiGait", 2, ("env.commands.contact_goal.params.min_lateral_gap=-0.1",)),
                 device="cpu", verbose=False)


def test_straight_plan_moves_each_foot_one_stride_per_cycle():
    N, E = 3, 4
    stride = torch.tensor([0.0, 0.1, 0.3])
    R = torch.tensor([2, 2, 4])
    local = torch.tensor([[0.19, 0.1], [0.19, -0.1], [-0.19, 0.1], [-0.19, -0.1]]).expand(N, E, 2)
    args = dict(theta0=torch.tensor([0.0, 0.5, -1.0]), origin=torch.zeros(N, 2), heading=torch.tensor([0.0, 1.0, 0.3]),
                yaw_rate=torch.zeros(N), stride=stride, rows_per_cycle=R, row_time=0.35, foot_local=local, height=0.02)
    n0 = torch.zeros(N, E, dtype=torch.long)
    p0 = foothold_positions(n0, **args)
    p1 = foothold_positions(n0 + R[:, None], **args)
    step = (p1 - p0)[..., :2].norm(dim=-1)
    assert torch.allclose(step, stride[:, None].expand(N, E), atol=1e-5)
    direction = torch.atan2((p1 - p0)[1, 0, 1], (p1 - p0)[1, 0, 0])
    assert math.isclose(direction.item(), 0.5 + 1.0, abs_tol=1e-5)   # theta0 + heading
    assert torch.allclose(p0[..., 2], torch.full((N, E), 0.02))
    # row 0 footholds are the local layout rotated by the initial yaw
    c, s = math.cos(0.5), math.sin(0.5)
    assert torch.allclose(p0[1, 0, :2], torch.tensor([c * 0.19 - s * 0.1, s * 0.19 + c * 0.1]), atol=1e-6)


def test_curved_plan_turns_at_the_yaw_rate():
    local = torch.zeros(1, 40, 2)  # 40 plan rows of one foot at the base reference
    args = dict(theta0=torch.zeros(1), origin=torch.zeros(1, 2), heading=torch.zeros(1), yaw_rate=torch.tensor([1.0]),
                stride=torch.tensor([0.2]), rows_per_cycle=torch.tensor([2]), row_time=0.35, foot_local=local, height=0.0)
    p = foothold_positions(torch.arange(40)[None], **args)[0]
    # chord of each row is 0.1 m and consecutive chords turn by yaw_rate * row_time
    chords = p[1:, :2] - p[:-1, :2]
    assert torch.allclose(chords.norm(dim=-1), torch.full((39,), 0.1), atol=1e-5)
    turn = torch.atan2(chords[1:, 1], chords[1:, 0]) - torch.atan2(chords[:-1, 1], chords[:-1, 0])
    assert torch.allclose(torch.remainder(turn + math.pi, 2 * math.pi) - math.pi, torch.full((38,), 0.35), atol=1e-4)


@pytest.fixture(scope="module")
def gait_env():
    torch.manual_seed(3)
    return make_env(small_task("Quadruped-MultiGait", 6), device="cpu", verbose=False)


def test_plan_is_reproducible_by_seed_and_inside_its_ranges(gait_env):
    g = gait_env.command_manager.get("contact_goal")
    torch.manual_seed(3)
    again = make_env(small_task("Quadruped-MultiGait", 6), device="cpu", verbose=False).command_manager.get("contact_goal")
    for name in ("gait", "stride", "width", "offsets", "heading", "yaw_rate"):
        assert torch.equal(getattr(g, name), getattr(again, name)), name
    p = g.params
    assert ((g.stride >= p.stride_length[0]) & (g.stride <= p.stride_length[1])).all()
    assert ((g.width >= p.stance_width[0]) & (g.width <= p.stance_width[1])).all()
    assert ((g.offsets >= p.foot_offset[0]) & (g.offsets <= p.foot_offset[1])).all()
    assert ((g.yaw_rate == 0) | ((g.yaw_rate >= -math.pi) & (g.yaw_rate <= math.pi))).all()
    durations = g.duration
    assert ((durations >= 0.34) & (durations <= 0.36)).all()


def test_rewards_on_hand_set_goals(gait_env):
    env = gait_env
    env.reset()
    for _ in range(20):  # settle on all four feet
        env.step(torch.zeros(env.num_envs, 12))
    g = env.command_manager.get("contact_goal")
    contact = env.robot.ee_contact
    assert contact.float().mean() > 0.9
    feet = env.robot.ee_pos_w
    offset = torch.tensor([0.05, 0.0, 0.0])
    g.location.copy_(feet + offset)                    # d = 0.05 m for every foot
    g.indicator.copy_(torch.tensor([True, True, False, False]).expand_as(g.indicator))
    g.time_left_contact.fill_(0.5 * g.params.delta)    # s <= delta: the air feet are reaching
    sigma, alpha = 0.25, 1.0
    k = math.exp(-0.05 / sigma**2)
    hold_expected = (1 + alpha * k) * contact[:, :2].float().sum(dim=1)   # FL, FR wanted and touching
    assert torch.allclose(cterms.contact_hold(env, "contact_goal", sigma, alpha), hold_expected, atol=1e-4)
    assert torch.allclose(cterms.contact_reach(env, "contact_goal", sigma), torch.full((6,), 2 * k), atol=1e-4)
    # a foot in the air earns detach reward only when it is not touching anything
    g.time_left_contact.fill_(0.3)
    assert torch.equal(cterms.contact_detach(env, "contact_goal"), (~contact[:, 2:]).float().sum(dim=1))
    assert torch.equal(cterms.contact_reach(env, "contact_goal", sigma), torch.zeros(6))
    # ... nor hold reward for feet the plan wants in the air
    g.indicator.zero_()
    assert torch.equal(cterms.contact_hold(env, "contact_goal", sigma, alpha), torch.zeros(6))
    dist = cterms.contact_goal_distance(env, "contact_goal")
    assert torch.allclose(dist, torch.full((6, 4), 0.05), atol=1e-5)


def test_detach_reward_for_lifted_feet():
    task = small_task("Quadruped-MultiGait", 2)
    env = make_env(task, device="cpu", verbose=False)
    env.robot.sim.qpos[:, 2] = 0.6                     # hold the robot in the air
    env.robot.sim.forward()
    g = env.command_manager.get("contact_goal")
    g.indicator.zero_()
    g.time_left_contact.fill_(0.3)
    # sensordata is from the last physics step: step once with the robot high above the floor
    env.robot.sim.step()
    assert not env.robot.ee_contact.any()
    assert torch.equal(cterms.contact_detach(env, "contact_goal"), torch.full((2,), 4.0))


def test_goals_advance_only_when_contact_and_base_rule_hold(gait_env):
    env = gait_env
    g = env.command_manager.get("contact_goal")
    env.reset()
    g.time_left_contact.fill_(0.01)
    g.indicator.copy_(env.robot.ee_contact)            # desired contact achieved everywhere
    g.location[..., :2] = env.robot.root_pos_w[:, None, :2]  # base right over the footholds
    g.indicator[0] = ~g.indicator[0]                   # except in env 0
    row = g.row.clone()
    env.command_manager.compute(env.step_dt)
    assert g.row[0] == row[0] and (g.row[1:] == row[1:] + 1).all()
    assert g.goal_reached.tolist() == [0.0] + [1.0] * 5
    assert g.metrics["goals_reached"][1:].eq(1).all()


def test_advance_without_swing_check_lets_an_early_landing_switch(gait_env):
    env = gait_env
    g = env.command_manager.get("contact_goal")
    env.reset()
    for _ in range(25):                                # settle standing
        env.step(torch.zeros(env.num_envs, env.num_actions))
    assert env.robot.ee_contact.all()

    def switches(swing_up: bool, indicator: list[bool]) -> bool:
        g.params.advance_swing_up = swing_up
        g.time_left_contact.fill_(0.01)
        g.indicator[:] = torch.tensor(indicator)
        g.location[..., :2] = env.robot.root_pos_w[:, None, :2]   # base right over the footholds
        row = g.row.clone()
        env.command_manager.compute(env.step_dt)
        return bool((g.row == row + 1).all())

    try:
        # Two feet wanted up but down (landed early): only the rule without the swing check switches.
        assert not switches(True, [True, False, False, True])
        assert switches(False, [True, False, False, True])
        # Every foot wanted down and down: both switch.
        assert switches(True, [True] * 4) and switches(False, [True] * 4)
        # Lifted off the ground (one physics step in the air), two feet wanted down hold the rule back.
        g.params.advance_swing_up = False
        env.robot.sim.qpos[:, 2] += 0.2
        g.time_left_contact.fill_(0.01)
        g.indicator[:] = torch.tensor([True, False, False, True])
        g.location[..., :2] = env.robot.root_pos_w[:, None, :2]
        row = g.row.clone()
        _, _, dones, _ = env.step(torch.zeros(env.num_envs, env.num_actions))
        assert not dones.any() and not env.robot.ee_contact.any()
        assert (g.row == row).all()
    finally:
        g.params.advance_swing_up = True
        env.reset()


# Equal thigh angles front and rear put all four feet at one height below the base.
LEVEL_POSE = [0.1, 0.9, -1.5, -0.1, 0.9, -1.5, 0.1, 0.9, -1.5, -0.1, 0.9, -1.5]


def _foot_offset_from_base(scene) -> np.ndarray:
    d = mujoco.MjData(scene.model)
    d.qpos[7:] = LEVEL_POSE
    d.qpos[2] = 0.5
    mujoco.mj_forward(scene.model, d)
    fl = scene.model.site("FL_foot").id
    return d.site_xpos[fl] - d.qpos[:3]


def test_contact_detection_on_known_scenes():
    """World 0 stands on the floor, world 1 hangs 10 cm above it, world 2 rests only its front-left
    foot on a block (the block stands where only world 2's robot is)."""
    probe = build_scene(SceneCfg(robot="go2"))
    off = _foot_offset_from_base(probe)
    block_xy = np.array([5.0, 0.0]) + off[:2]
    block_top = 0.08
    scene = build_scene(SceneCfg(robot="go2", terrain=TerrainCfg(boxes=[
        BoxCfg(pos=[float(block_xy[0]), float(block_xy[1]), block_top / 2], size=[0.05, 0.05, block_top / 2])])))
    sim = Simulation(scene.model, SimCfg(), num_envs=3, device="cpu")
    robot = Articulation(scene, sim)
    q = np.tile(scene.model.qpos0, (3, 1))
    q[:, 7:] = LEVEL_POSE
    foot_r = 0.022
    q[0, 2] = -off[2] + foot_r - 0.001                 # feet just touching the floor
    q[1, 2] = -off[2] + foot_r + 0.10
    q[2, :2] = [5.0, 0.0]
    q[2, 2] = -off[2] + foot_r + block_top - 0.001     # FL on the block, others 8 cm above the floor
    sim.qpos[:] = torch.tensor(q, dtype=torch.float32)
    sim.ctrl_target[:] = sim.qpos[:, 7:]
    sim.forward()
    sim.step()
    assert robot.ee_contact.int().tolist() == [[1, 1, 1, 1], [0, 0, 0, 0], [1, 0, 0, 0]]


def test_multigait_trains_and_reports_contact_metrics(tmp_path):
    metrics = train_and_play(tmp_path, "Quadruped-MultiGait", num_envs=4, play_steps=30)
    assert 0.0 <= metrics["hamming_distance"] <= 1.0
    assert metrics["contact_location_error"] is None or metrics["contact_location_error"] >= 0.0


def test_goal_markers_are_coloured_by_phase(gait_env):
    import play

    g = gait_env.command_manager.get("contact_goal")
    g.indicator[0] = torch.tensor([True, False, False, True])
    g.time_left_contact[0] = 0.5 * g.params.delta     # reach: s <= delta
    markers = play.goal_markers(gait_env, 0)
    assert len(markers) == 8  # p_1 and p_2 of four feet
    colours = [tuple(m.rgba) for m in markers[::2]]
    hold, reach = g.PHASE_COLOURS["hold"], g.PHASE_COLOURS["reach"]
    assert colours == [hold, reach, reach, hold]


def test_foothold_heights_follow_the_terrain():
    from contact_explicit.sim.scene import TerrainHeight

    terrain = TerrainHeight(TerrainCfg(boxes=[BoxCfg(pos=[1.0, 0.0, 0.05], size=[0.2, 0.2, 0.05])]), "cpu")
    xy = torch.tensor([[0.0, 0.0], [1.1, 0.1], [1.3, 0.0], [0.85, -0.19]])
    assert torch.allclose(terrain(xy), torch.tensor([0.0, 0.1, 0.0, 0.1]))
    local = torch.tensor([[[0.0, 0.0], [1.1, 0.1]]])
    p = foothold_positions(torch.zeros(1, 2, dtype=torch.long), torch.zeros(1), torch.zeros(1, 2), torch.zeros(1),
                           torch.zeros(1), torch.zeros(1), torch.tensor([2]), 0.35, local, 0.022, terrain)
    assert torch.allclose(p[0, :, 2], torch.tensor([0.022, 0.122]))


def _multigait_env(seed: int, num_envs: int, *overrides: str):
    """A small CPU Quadruped-MultiGait env, seeded, and its contact-goal command."""
    torch.manual_seed(seed)
    env = make_env(small_task("Quadruped-MultiGait", num_envs, overrides), device="cpu", verbose=False)
    return env, env.command_manager.get("contact_goal")


def test_evaluation_reports_each_gait():
    from contact_explicit.rl.evaluate import evaluate

    env, g = _multigait_env(5, 6)
    g.gait.copy_(torch.tensor([0, 0, 1, 2, 3, 4]))   # trot twice, then pace, bound, jump, crawl
    warmup, steps = 26, 34
    ham = torch.zeros(6, dtype=torch.float64)
    n = torch.zeros(6, dtype=torch.float64)
    wanted = {}

    def check(step, evaluator):
        # The goal the policy acts on in the next step is the one the command holds now.
        if step > warmup + 1:   # the evaluator measures after warmup_steps = warmup + 1
            valid = (env.episode_length_buf >= 25).double()
            ham.add_((wanted["prev"] != env.robot.ee_contact).double().mean(dim=1) * valid)
            n.add_(valid)
        wanted["prev"] = g.indicator.clone()

    metrics = evaluate(env, FlailPolicy(env.num_actions), steps=steps, warmup_steps=warmup + 1, callback=check)
    assert n.sum() > 0 and len(set(ham.tolist())) > 2   # per-step mismatches vary: a real check
    for gait, envs in {"trot": [0, 1], "pace": [2], "bound": [3], "jump": [4], "crawl": [5]}.items():
        expected = float(ham[envs].sum() / n[envs].sum())
        assert metrics[f"{gait}/hamming_distance"] == pytest.approx(expected, abs=1e-9), gait
        assert math.isnan(metrics[f"{gait}/fall_rate"]) or 0.0 <= metrics[f"{gait}/fall_rate"] <= 1.0
    assert metrics["hamming_distance"] == pytest.approx(float(ham.sum() / n.sum()), abs=1e-9)


def test_evaluation_per_episode_mean_and_standard_error():
    from contact_explicit.rl.evaluate import evaluate

    env, g = _multigait_env(6, 4, "env.episode_length_s=0.7")
    run_ham = torch.zeros(4, dtype=torch.float64)
    run_n = torch.zeros(4, dtype=torch.float64)
    episodes: list[float] = []
    state = {}

    def check(step, evaluator):   # warmup_steps=0: every step counts
        if "prev" in state:
            valid = (env.episode_length_buf >= 25).double()
            run_ham.add_((state["prev"] != env.robot.ee_contact).double().mean(dim=1) * valid)
            run_n.add_(valid)
            ended = (env.episode_length_buf == 0) & (run_n > 0)   # reset in this step
            episodes.extend((run_ham[ended] / run_n[ended]).tolist())
            run_ham[env.episode_length_buf == 0] = 0.0
            run_n[env.episode_length_buf == 0] = 0.0
        state["prev"] = g.indicator.clone()

    # 35-step episodes, 80 steps: every env finishes two (the first step has no "prev": the
    # evaluator's first measured step needs episode step 25 anyway).
    metrics = evaluate(env, FlailPolicy(env.num_actions), steps=80, warmup_steps=0, callback=check)
    ep = torch.tensor(episodes, dtype=torch.float64)
    assert len(episodes) == metrics["measured_episodes"] == 8
    assert metrics["hamming_distance_episode_mean"] == pytest.approx(float(ep.mean()), abs=1e-9)
    assert metrics["hamming_distance_episode_se"] == pytest.approx(float(ep.std() / math.sqrt(len(ep))), abs=1e-9)
    gaits = g.gait_table.names
    assert sum(metrics[f"{n}/measured_episodes"] for n in gaits) == 8
    assert 0.0 <= metrics["goals_at_least_4_share"] <= 1.0


def test_evaluation_longest_streak_of_goals_in_a_row():
    from contact_explicit.rl.evaluate import evaluate

    # Plans given up after 0.04 s overdue: flailing feet both reach and miss goals in 1.2 s episodes.
    env, g = _multigait_env(7, 4, "env.episode_length_s=1.2", "env.commands.contact_goal.params.max_overdue_s=0.04")
    streak, longest, goals = torch.zeros(4), torch.zeros(4), torch.zeros(4)
    episodes: list[tuple[float, float]] = []   # (longest streak, goals) per ended episode

    def check(step, evaluator):
        assert not (g.goal_reached * g.goal_missed).any()   # a goal is reached or given up, not both
        goals.add_(g.goal_reached)
        streak.copy_((streak + g.goal_reached) * (1.0 - g.goal_missed))
        longest.copy_(torch.maximum(longest, streak))
        ended = env.episode_length_buf == 0
        episodes.extend(zip(longest[ended].tolist(), goals[ended].tolist()))
        for t in (streak, longest, goals):
            t[ended] = 0.0

    metrics = evaluate(env, FlailPolicy(env.num_actions), steps=120, warmup_steps=0, callback=check, goals_at_least=2)
    ep = torch.tensor(episodes, dtype=torch.float64)
    assert len(episodes) == metrics["measured_episodes"] == 8
    # Some episode's streak was cut short by a missed goal: the reset is exercised.
    assert (ep[:, 0] < ep[:, 1]).any() and (ep[:, 0] > 0).any(), ep
    assert metrics["longest_goal_streak_episode_mean"] == pytest.approx(float(ep[:, 0].mean()), abs=1e-9)
    assert metrics["goals_reached_episode_mean"] == pytest.approx(float(ep[:, 1].mean()), abs=1e-9)
    assert metrics["goal_streak_at_least_2_share"] == pytest.approx(float((ep[:, 0] >= 2).double().mean()), abs=1e-9)


def test_nominal_footholds_are_the_default_pose_feet(gait_env):
    """foot_x: null takes the feet at the default pose (plain MuJoCo kinematics at build time),
    which the batched backend reproduces once the default pose is written with a random yaw."""
    from contact_explicit.utils.math import quat_apply_inverse

    env, robot = gait_env, gait_env.robot
    g = env.command_manager.get("contact_goal")
    assert torch.equal(g._foot_x, robot.default_ee_pos_b[:, 0])
    N = env.num_envs
    mask = torch.ones(N, dtype=torch.bool)
    yaw = torch.rand(N) * 6.0 - 3.0
    quat = torch.stack([torch.cos(yaw / 2), torch.zeros(N), torch.zeros(N), torch.sin(yaw / 2)], dim=1)
    zeros = torch.zeros(N, 3)
    robot.write_root_state(mask, torch.tensor([[1.0, -2.0, 0.6]]).expand(N, 3), quat, zeros, zeros)
    robot.write_joint_state(mask, robot.default_joint_pos.expand(N, -1), torch.zeros(N, robot.num_joints))
    env.sim.forward()
    q = robot.root_quat_w[:, None, :].expand(-1, robot.num_ee, -1)
    feet_b = quat_apply_inverse(q, robot.ee_pos_w - robot.root_pos_w[:, None, :])
    torch.testing.assert_close(feet_b, robot.default_ee_pos_b.expand(N, -1, -1), atol=1e-5, rtol=0)
    # Go2 layout: front feet ahead of the base, rear feet behind, left positive y, all below.
    x, y, z = robot.default_ee_pos_b.unbind(-1)
    assert (x[:2] > 0.1).all() and (x[2:] < -0.1).all() and (y[[0, 2]] > 0).all() and (y[[1, 3]] < 0).all()
    assert (z < -0.2).all()


def test_plan_tracking_profile_counts_deviation_by_step_of_the_command():
    from plan_tracking import CommandStepProfile

    prof = CommandStepProfile(num_envs=2, max_step=2)
    T, F = True, False
    # env 0: one end-effector pair wants [1, 0]; env 1 wants [0, 0].
    wanted = torch.tensor([[T, F], [F, F]])
    # step 0 of both commands: env 0 matches, env 1 has one foot down (deviation 0.5).
    prof.update(wanted, torch.tensor([[T, F], [T, F]]), advanced=torch.tensor([F, F]), reset=torch.tensor([F, F]))
    # step 1: env 0 has both wrong (1.0) and advances; env 1 is reset (not counted, restarts at 0).
    prof.update(wanted, torch.tensor([[F, T], [T, T]]), advanced=torch.tensor([T, F]), reset=torch.tensor([F, T]))
    # step 0 again for both: env 0 half wrong (0.5), env 1 right (0).
    prof.update(wanted, torch.tensor([[T, T], [F, F]]), advanced=torch.tensor([F, F]), reset=torch.tensor([F, F]))
    # steps 1, 2 and 3 (3 pooled with 2): env 0 right, then half wrong twice; env 1 right throughout.
    prof.update(wanted, torch.tensor([[T, F], [F, F]]), advanced=torch.tensor([F, F]), reset=torch.tensor([F, F]))
    prof.update(wanted, torch.tensor([[F, F], [F, F]]), advanced=torch.tensor([F, F]), reset=torch.tensor([F, F]))
    prof.update(wanted, torch.tensor([[F, F], [F, F]]), advanced=torch.tensor([F, F]), reset=torch.tensor([F, F]))
    dev, share = prof.result()
    # step 0: (0 + 0.5 + 0.5 + 0) / 4; step 1: env 0's 1.0, then 0 and 0 -> 1/3; step 2+: 0.5, 0, 0.5, 0 -> 0.25.
    assert torch.allclose(dev, torch.tensor([0.25, 1 / 3, 0.25]))
    assert torch.allclose(share, torch.tensor([4, 3, 4]) / 11)


def test_swing_profile_tells_taps_from_landings_and_late_lift_offs():
    from plan_tracking import SwingProfile

    prof = SwingProfile(num_envs=2, num_ee=2, settle=2)
    T, F = True, False
    wanted = torch.tensor([[F, T], [F, T]])   # foot 0 swings, foot 1 stands (never counted)
    no = torch.tensor([F, F])

    def step(c0, c1, advanced=no, reset=no):   # contact of foot 0 in env 0 and env 1; foot 1 down
        prof.update(wanted, torch.tensor([[c0, T], [c1, T]]), advanced=advanced, reset=reset)

    # env 0: still down at step 0, up, touches at step 2, up again at 3, switch at 4 in the air (a tap).
    # env 1: up until it lands at step 3 and stays down through the switch at 4.
    for c0, c1 in [(T, F), (F, F), (T, F), (F, T)]:
        step(c0, c1)
    step(F, T, advanced=torch.tensor([T, T]))
    # Next commands: env 0 is reset with its foot down (dropped); env 1 lifts only at step 2, the
    # settle step (a late lift-off, no touch-down), and switches at 3.
    step(T, T, reset=torch.tensor([T, F]))
    step(F, T)
    step(F, F)
    step(F, F, advanced=torch.tensor([F, T]))
    r = prof.result()
    assert r["swing_commands"] == 3
    assert r["touched"] == pytest.approx(2 / 3) and r["tapped"] == pytest.approx(1 / 3)
    assert r["down_at_switch"] == pytest.approx(1 / 3) and r["late_lift"] == pytest.approx(2 / 3)


def test_command_deviation_counts_a_foot_wrong_for_half_of_a_command_or_more():
    from contact_explicit.rl.evaluate import count_command_deviations

    run = torch.zeros(2, 2 + 2, dtype=torch.float64)
    no, yes = torch.tensor([False, False]), torch.tensor([True, True])
    # A command ends in a measured step: the next one counts from its first step on.
    assert count_command_deviations(run, torch.zeros(2, 2, dtype=torch.bool), yes, yes, no)[1].tolist() == [0, 0]
    # Ten steps. Env 0: foot 0 wrong in 4 of them (a late lift-off, say), foot 1 in 5.
    # Env 1: both feet right, but its episode ends at the last step.
    for k in range(10):
        differs = torch.tensor([[k < 4, k >= 5], [False, False]])
        last = k == 9
        deviating, closed = count_command_deviations(run, differs, yes, torch.tensor([last, False]),
                                                     torch.tensor([False, last]))
        if not last:
            assert closed.tolist() == [0, 0]
    assert deviating.tolist() == [1.0, 0.0] and closed.tolist() == [1.0, 0.0]
    # Env 1's next command began in an episode's first step, env 0's after a measured end: only env 0's counts.
    for k in range(3):
        deviating, closed = count_command_deviations(run, torch.ones(2, 2, dtype=torch.bool), yes, yes if k == 2 else no, no)
    assert deviating.tolist() == [2.0, 0.0] and closed.tolist() == [1.0, 0.0]
    # Steps left unmeasured do not count towards the half.
    count_command_deviations(run, torch.zeros(2, 2, dtype=torch.bool), yes, no, no)      # 1 right step
    for _ in range(3):
        count_command_deviations(run, torch.ones(2, 2, dtype=torch.bool), no, no, no)    # 3 unmeasured wrong ones
    deviating, closed = count_command_deviations(run, torch.zeros(2, 2, dtype=torch.bool), yes, yes, no)
    assert deviating.tolist() == [0.0, 0.0] and closed.tolist() == [1.0, 1.0]


def test_evaluation_per_command_deviation_per_gait():
    from contact_explicit.rl.evaluate import evaluate

    # 5-step commands given up after 0.04 s overdue: flailing feet close many commands quickly.
    env, g = _multigait_env(8, 5, "env.commands.contact_goal.params.command_duration=[0.1,0.1]",
                            "env.commands.contact_goal.params.max_overdue_s=0.04")
    g.gait.copy_(torch.arange(5))                    # trot, pace, bound, jump, crawl
    E = env.robot.num_ee
    run = [{"wrong": [0] * E, "n": 0, "fresh": False} for _ in range(5)]
    deviating, closed = [0] * 5, [0] * 5
    state = {}

    def check(step, evaluator):   # a plain per-env record of every command
        done = (env.episode_length_buf == 0).tolist()
        valid = (env.episode_length_buf >= 25).tolist()
        contact = env.robot.ee_contact.tolist()
        for i in range(5):
            r = run[i]
            if valid[i] and "prev" in state:
                r["n"] += 1
                r["wrong"] = [w + (state["prev"][i][e] != contact[i][e]) for e, w in enumerate(r["wrong"])]
            ended = bool(g.advanced[i])
            if ended and not done[i] and r["fresh"] and r["n"] > 0:
                closed[i] += 1
                deviating[i] += sum(2 * w >= r["n"] for w in r["wrong"])
            if ended or done[i]:
                run[i] = {"wrong": [0] * E, "n": 0, "fresh": ended and valid[i] and not done[i]}
        state["prev"] = g.indicator.tolist()

    metrics = evaluate(env, FlailPolicy(env.num_actions), steps=90, warmup_steps=0, callback=check)
    assert min(closed) >= 5 and 0 < sum(deviating) < E * sum(closed), (closed, deviating)
    for i, gait in enumerate(g.gait_table.names):
        assert metrics[f"{gait}/measured_commands"] == closed[i]
        assert metrics[f"{gait}/hamming_distance_per_command"] == pytest.approx(deviating[i] / (E * closed[i])), gait
    assert metrics["hamming_distance_per_command"] == pytest.approx(sum(deviating) / (E * sum(closed)))


def test_lateral_gaps_are_left_right_distances_per_pair_negative_where_feet_cross():
    from contact_explicit.mdp.commands.contact_goal import lateral_gaps

    side, pair = torch.tensor([1, -1, 1, -1]), torch.tensor([0, 0, 1, 1])
    foot_local = torch.zeros(2, 4, 2)
    foot_local[0, :, 1] = torch.tensor([0.10, -0.10, 0.15, -0.05])   # both pairs 0.2 m apart
    foot_local[1, :, 1] = torch.tensor([0.02, 0.05, 0.10, -0.10])    # front feet cross by 3 cm
    torch.testing.assert_close(lateral_gaps(foot_local, side, pair, 2), torch.tensor([[0.2, 0.2], [-0.03, 0.2]]))
    # Two left feet and one right in a pair: the lower left one counts.
    three = torch.tensor([[[0.0, 0.3], [0.0, 0.12], [0.0, -0.1]]])
    torch.testing.assert_close(lateral_gaps(three, torch.tensor([1, 1, -1]), torch.tensor([0, 0, 0]), 1),
                               torch.tensor([[0.22]]))


def test_binned_rates_count_falls_and_episodes_per_bin():
    from fall_breakdown import GAP_EDGES, binned_rates

    values = torch.tensor([-0.1, 0.05, 0.05, 0.15, 0.3])
    fell = torch.tensor([True, False, True, False, False])
    assert binned_rates(values, fell, GAP_EDGES) == [(-math.inf, 0.0, 1, 1), (0.0, 0.1, 1, 2), (0.1, 0.2, 0, 1),
                                                     (0.2, math.inf, 0, 1)]


def test_fall_recorder_on_tipped_robots(gait_env):
    # Tip envs 1 and 4 past the bad_orientation limit (1.2 rad) after 3 steps, env 1 pushed 2 steps
    # earlier: exactly their two episodes end, both falls, with the plans they ran under.
    from fall_breakdown import FallRecorder

    env, g = gait_env, gait_env.command_manager.get("contact_goal")
    env.reset()
    rec = FallRecorder(env, g)
    zero = torch.zeros(env.num_envs, env.num_actions)
    env.event_manager.interval_time_left["push"][1] = 0.0   # fires in the first step
    for _ in range(3):
        before = rec.features()
        _, _, dones, _ = env.step(zero)
        rec.update(before, dones)
    assert not dones.any()
    robot, tip = env.robot, torch.tensor([False, True, False, False, True, False])
    quat = torch.tensor([math.cos(0.75), math.sin(0.75), 0.0, 0.0]).expand(env.num_envs, -1)  # 1.5 rad about x
    robot.write_root_state(tip, robot.root_pos_w + torch.tensor([0.0, 0.0, 0.1]), quat,
                           torch.zeros(env.num_envs, 3), torch.zeros(env.num_envs, 3))
    before = rec.features()
    _, _, dones, _ = env.step(zero)
    rec.update(before, dones)
    assert torch.equal(dones.bool(), tip)
    r = rec.result(g.gait_table.names, [0.0, 0.1, 0.2, math.inf])
    assert (r["episodes"], r["falls"]) == (2, 2)
    assert r["fall_terms"] == {"base_contact": 0, "bad_orientation": 2}   # time_out is no fall term
    assert r["falls_within_1_5_s_of_event"] == 1
    assert r["fall_since_event_s"] == [round(3 * env.step_dt, 2)]   # pushed in step 1, fell in step 4
    assert r["fall_age_s_quartiles"] == pytest.approx([4 * env.step_dt] * 3)
    # 24 env steps; env 1 is within 1.5 s of its push in steps 2-4 (the push step itself comes first).
    assert r["steps_within_1_5_s_of_event_share"] == pytest.approx(3 / 24)
    held = r["overdue_falls_held_by"]
    assert sum(held.values()) <= r["falls_while_overdue"] <= 2
    gaps = g.pair_gaps().min(dim=1).values[tip]
    counted = [b for b in r["by_lateral_gap"] if b["episodes"]]
    assert sum(b["episodes"] for b in counted) == 2
    assert all(any(b["bin"][0] <= float(x) < b["bin"][1] for b in counted) for x in gaps)
    names = g.gait_table.names
    for i in g.gait[tip].tolist():
        assert r["by_gait"][names[i]]["all"]["falls"] >= 1


def test_fall_recorder_tells_what_holds_a_plan_back(gait_env):
    # The plan starts under the robot (footholds' centre within 0.3 m of the base): nothing far;
    # a base moved 1 m away is too far for the progress rule; the contact part is I_1 against contact.
    from fall_breakdown import FallRecorder

    env, g = gait_env, gait_env.command_manager.get("contact_goal")
    env.reset()
    rec = FallRecorder(env, g)
    assert not rec.features()["far"].any()
    robot, moved = env.robot, torch.tensor([True, False, False, False, False, False])
    robot.write_root_state(moved, robot.root_pos_w + torch.tensor([1.0, 0.0, 0.0]), robot.root_quat_w.clone(),
                           torch.zeros(env.num_envs, 3), torch.zeros(env.num_envs, 3))
    f = rec.features()
    assert torch.equal(f["far"], moved)
    assert torch.equal(f["mismatch"], (robot.ee_contact != g.indicator).any(dim=1))
