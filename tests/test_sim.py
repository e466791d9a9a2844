"""The simulation backend against plain MuJoCo on the same compiled model."""

from __future__ import annotations

import copy
import re

import mujoco
import numpy as np
import pytest
import torch

from contact_explicit.robots.robot_cfg import INTEGRATORS, load_robot_cfg
from contact_explicit.sim import SceneCfg, SimCfg, Simulation, build_scene
from contact_explicit.sim.objects import ObjectCfg, TableCfg
from contact_explicit.sim.scene import ContactSensorCfg
from contact_explicit.utils.config import ConfigError

import grasp_slip


@pytest.fixture(scope="module")
def scene():
    return build_scene(SceneCfg(robot="go2", contact_sensors={"base": ContactSensorCfg(bodies="base")}))


def _initial_qpos(mjm, num_worlds):
    """Standing pose at slightly different heights per world."""
    q = np.tile(mjm.qpos0, (num_worlds, 1))
    q[:, 2] = 0.33 + 0.02 * np.arange(num_worlds)
    q[:, 7:] = np.array([0.1, 0.8, -1.5, -0.1, 0.8, -1.5, 0.1, 1.0, -1.5, -0.1, 1.0, -1.5])
    return q


@pytest.mark.parametrize("integrator", ["euler", "implicitfast"])
def test_physics_matches_plain_mujoco(scene, integrator):
    mjm = copy.deepcopy(scene.model)  # Simulation writes its options into the model
    n, env_steps = 3, 10
    sim = Simulation(mjm, SimCfg(decimation=4, integrator=integrator), num_envs=n, device="cpu")
    assert mjm.opt.integrator == INTEGRATORS[integrator]  # plain MuJoCo below steps the same options
    q0 = _initial_qpos(mjm, n)
    ctrl = q0[:, 7:] + 0.2 * np.random.default_rng(0).uniform(-1, 1, (n, mjm.nu))
    sim.qpos[:] = torch.tensor(q0, dtype=torch.float32)
    sim.ctrl_target[:] = torch.tensor(ctrl, dtype=torch.float32)
    sim.forward()
    for _ in range(env_steps):
        sim.step()
    for w in range(n):
        d = mujoco.MjData(mjm)
        d.qpos[:] = q0[w].astype(np.float32)
        d.ctrl[:] = ctrl[w].astype(np.float32)
        for _ in range(env_steps * 4):
            mujoco.mj_step(mjm, d)
        err = np.abs(sim.qpos[w].numpy() - d.qpos).max()
        assert err < 2e-3, f"world {w}: qpos differs from MuJoCo by {err}"
        # the robot actually moved: the comparison is not between two resting states
        assert np.abs(d.qpos - q0[w]).max() > 0.01


def test_masked_reset_leaves_other_worlds_untouched(scene):
    sim = Simulation(scene.model, SimCfg(), num_envs=4, device="cpu")
    sim.qpos[:] = torch.tensor(_initial_qpos(scene.model, 4), dtype=torch.float32)
    sim.ctrl_target[:] = sim.qpos[:, 7:]
    for _ in range(3):
        sim.step()
    before = sim.qpos.clone()
    sim.reset_mask[:] = torch.tensor([False, True, False, True])
    sim.reset()
    qpos0 = torch.tensor(scene.model.qpos0, dtype=torch.float32)
    assert torch.equal(sim.qpos[[0, 2]], before[[0, 2]])
    assert torch.allclose(sim.qpos[[1, 3]], qpos0.expand(2, -1))
    assert torch.all(sim.qvel[[1, 3]] == 0)


def test_contact_sensor_reports_base_on_floor(scene):
    sim = Simulation(scene.model, SimCfg(), num_envs=2, device="cpu")
    q = _initial_qpos(scene.model, 2)
    q[1, 2] = 0.05  # world 1: upside down, the trunk resting on the ground
    q[1, 3:7] = [0.0, 1.0, 0.0, 0.0]
    sim.qpos[:] = torch.tensor(q, dtype=torch.float32)
    sim.ctrl_target[:] = sim.qpos[:, 7:]
    sim.step()
    found = sim.sensordata[:, scene.sensors["base"].found_adr[0]]
    assert found[0] == 0 and found[1] > 0


def test_overflow_is_reported_with_the_config_key(scene):
    sim = Simulation(scene.model, SimCfg(njmax=4), num_envs=2, device="cpu")
    sim.qpos[:] = torch.tensor(_initial_qpos(scene.model, 2), dtype=torch.float32)
    sim.qpos[:, 2] = 0.28
    sim.step()
    report = sim.overflow_report()
    assert report is not None and "sim.njmax" in report


def test_num_envs_must_be_positive(scene):
    with pytest.raises(ConfigError, match="num_envs must be an integer >= 1, got 0"):
        Simulation(scene.model, SimCfg(), num_envs=0, device="cpu")


def test_bad_solver_options_name_the_key(scene):
    with pytest.raises(ConfigError, match="sim.impratio must be > 0, got 0"):
        Simulation(copy.deepcopy(scene.model), SimCfg(impratio=0.0), num_envs=1, device="cpu")
    with pytest.raises(ConfigError, match="sim.cone: unknown cone 'round'; valid: pyramidal, elliptic"):
        Simulation(copy.deepcopy(scene.model), SimCfg(cone="round"), num_envs=1, device="cpu")
    with pytest.raises(ConfigError, match="sim.integrator: unknown integrator 'rk5'; valid: euler, implicitfast"):
        Simulation(copy.deepcopy(scene.model), SimCfg(integrator="rk5"), num_envs=1, device="cpu")


def test_the_scene_integrates_as_its_robot_asks(tmp_path):
    # g1_arms' stand has a kd that only implicit integration of the actuators keeps stable.
    assert build_scene(SceneCfg(robot="go2")).model.opt.integrator == mujoco.mjtIntegrator.mjINT_EULER
    assert build_scene(SceneCfg(robot="g1_arms")).model.opt.integrator == mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    robot = load_robot_cfg("go2")
    bad = tmp_path / "go2.yaml"
    bad.write_text(f"name: go2\nmjcf: {robot.mjcf_path}\nbase_body: base\ninit_pos: [0, 0, 0.35]\nintegrator: rk4\n")
    with pytest.raises(ConfigError, match="robot 'go2': unknown integrator 'rk4'; valid: euler, implicitfast"):
        load_robot_cfg(str(bad))


def test_mjcf_that_fails_to_compile_is_reported(tmp_path):
    bad = tmp_path / "bad.xml"
    bad.write_text("<mujoco><worldbody><body name='base'><geom type='box'/></body></worldbody></mujoco>")
    cfg = tmp_path / "bad.yaml"
    cfg.write_text(f"name: bad\nmjcf: {bad}\nbase_body: base\ninit_pos: [0, 0, 1]\n")
    with pytest.raises(ConfigError, match="failed to (load|compile)"):
        build_scene(SceneCfg(robot=str(cfg)))


@pytest.mark.parametrize("cone, impratio", [("pyramidal", 1.0), ("elliptic", 10.0)])
def test_squeezed_box_slip_matches_mujoco(cone, impratio):
    # Two sphere hands squeeze the 0.6 kg bimanual box from the sides; gravity pulls it down.
    mjm = grasp_slip.grasp_model()
    sim = Simulation(mjm, SimCfg(decimation=5, cone=cone, impratio=impratio), num_envs=2, device="cpu")
    assert mjm.opt.impratio == impratio  # the options reach the model both simulators run
    sim.ctrl_target[:] = 5.0  # N, 2.5x what friction 2 needs to carry the box without slip
    z = []
    for _ in range(80):  # 2 s
        sim.step()
        z.append(sim.qpos[0, 2].item())
    _, plain_drop = grasp_slip.box_slip(mjm, 5.0, seconds=2.0)
    assert abs(z[-1] - (1.0 - plain_drop)) < 2e-3, f"box height {z[-1]:.4f} differs from MuJoCo's {1.0 - plain_drop:.4f}"
    slip = z[39] - z[79]  # drop over the second second, once the contacts have settled
    if cone == "pyramidal":
        # MuJoCo's soft pyramidal cone lets a squeezed box creep (~3.7 cm/s here): the reason
        # the bimanual tasks run elliptic cones with impratio 10.
        assert slip > 0.02
    else:
        assert slip < 0.003


SLIDE_XML = """
<mujoco>
  <option timestep="0.002"/>
  <worldbody>
    <geom type="plane" size="5 5 0.1" friction="1 0.005 0.0001"/>
    <body pos="0 0 0.05"><freejoint/>
      <geom name="box" type="box" size="0.05 0.05 0.05" mass="1" friction="0.3 0.005 0.0001" priority="1"/></body>
  </worldbody>
</mujoco>"""


def test_sliding_friction_follows_geom_priority_and_per_world_values():
    # A box pushed to 2 m/s on a floor of friction 1.0 slows at mu * g with mu its own friction,
    # not the floor's: the priority rule the scene relies on (see PRIORITY_* in sim/scene.py),
    # and the per-world friction that randomize_friction writes.
    mjm = mujoco.MjModel.from_xml_string(SLIDE_XML)
    sim = Simulation(mjm, SimCfg(dt=0.002, decimation=10), num_envs=2, device="cpu")
    box = mjm.geom("box").id
    sim.model_fields["geom_friction"][1, box, 0] = 0.6  # world 1 only
    for _ in range(5):  # settle on the floor
        sim.step()
    sim.qvel[:, 0] = 2.0
    start = sim.qvel[:, 0].clone()
    for _ in range(10):  # 0.2 s
        sim.step()
    decel = (start - sim.qvel[:, 0]) / 0.2
    assert decel.numpy() == pytest.approx([0.3 * 9.81, 0.6 * 9.81], rel=0.05)
    d = mujoco.MjData(mjm)
    for _ in range(50):
        mujoco.mj_step(mjm, d)
    d.qvel[0] = 2.0
    for _ in range(100):
        mujoco.mj_step(mjm, d)
    assert abs(float(sim.qvel[0, 0]) - d.qvel[0]) < 1e-2


def test_scene_contacts_take_the_configured_friction(scene):
    # Feet on the floor slide with the feet's friction (the one domain randomisation varies) ...
    mjm = copy.deepcopy(scene.model)
    feet = [mjm.geom(ee.geom).id for ee in scene.robot.end_effectors]
    mjm.geom_friction[feet, 0] = 0.4
    d = mujoco.MjData(mjm)
    d.qpos[:] = _initial_qpos(mjm, 1)[0]
    d.qpos[2] = 0.3
    mujoco.mj_forward(mjm, d)
    foot_contacts = [c for c in d.contact[:d.ncon] if c.geom1 in feet or c.geom2 in feet]
    assert foot_contacts and all(c.friction[0] == pytest.approx(0.4) for c in foot_contacts)
    # ... and a box on a table with the table's, though the box's own friction (for the hands) is higher.
    table = TableCfg(friction=[0.8, 0.005, 0.0001])
    box = ObjectCfg(friction=[2.0, 0.005, 0.0001], pos=[0.3, 0.0, 0.0], on_table=True)
    m = build_scene(SceneCfg(robot="g1_arms", table=table, objects={"object": box})).model
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    pair = {m.geom("table").id, m.geom("object").id}
    under = [c for c in d.contact[:d.ncon] if {c.geom1, c.geom2} == pair]
    assert under and all(c.friction[0] == pytest.approx(0.8) for c in under)


def _default_pose(m, d, robot: str) -> None:
    """Write the robot config's default joint positions into ``d.qpos``."""
    for pattern, value in load_robot_cfg(robot).default_joint_pos.items():
        for j in range(m.njnt):
            if re.fullmatch(pattern, m.joint(j).name):
                d.qpos[m.jnt_qposadr[j]] = value


@pytest.mark.parametrize("partner", [None, "object"])
def test_end_effector_contacts_can_be_restricted_to_the_object(partner):
    # Both hands rest on a table top; a box on the table touches the left hand only. Counting any
    # contact, both hands report one; counting only the object's (scene.ee_contact_with), only the
    # left. The batched backend's sensors agree with plain MuJoCo's contact list of the same state.
    free = build_scene(SceneCfg(robot="g1_arms")).model
    d = mujoco.MjData(free)
    _default_pose(free, d, "g1_arms")                                 # hands held in front, clear of the body
    mujoco.mj_forward(free, d)
    lh, rh = d.site("left_hand").xpos.copy(), d.site("right_hand").xpos.copy()
    radius = float(free.geom_size[free.geom("left_hand").id, 0])
    top = lh[2] - radius + 0.002                                     # 2 mm into both hands
    table = TableCfg(pos=[lh[0], 0.0, top / 2], size=[0.1, 0.35, top / 2])
    box_y = lh[1] - radius + 0.002 - 0.1                              # its +y face 2 mm into the left hand
    box = ObjectCfg(size=[0.2, 0.2, 0.23], pos=[lh[0], box_y, 0.0], on_table=True)
    assert box_y - 0.1 > rh[1] + radius                              # clear of the right hand
    scene = build_scene(SceneCfg(robot="g1_arms", table=table, objects={"object": box}, ee_contact_with=partner))
    m = scene.model
    d = mujoco.MjData(m)
    _default_pose(m, d, "g1_arms")
    mujoco.mj_forward(m, d)
    hands = [m.geom(ee.geom).id for ee in scene.robot.end_effectors]
    counted = {m.geom("object").id} if partner else {m.geom("object").id, m.geom("table").id}
    truth = [any({c.geom1, c.geom2} & counted and h in (c.geom1, c.geom2) for c in d.contact[:d.ncon]) for h in hands]
    assert truth == ([True, False] if partner else [True, True])

    sim = Simulation(m, SimCfg(), num_envs=1, device="cpu")
    sim.qpos[:] = torch.tensor(d.qpos, dtype=torch.float32)
    sim.ctrl_target[:] = sim.qpos[:, 7:7 + m.nu]                     # robot joints follow its free joint
    sim.step()                                                       # sensors are computed in the step
    found = sim.sensordata[0, scene.sensors["end_effectors"].found_adr] > 0
    assert found.tolist() == truth


def test_ee_contact_with_must_name_a_scene_object():
    with pytest.raises(ConfigError, match="scene.ee_contact_with: unknown object 'box'; scene objects: object"):
        SceneCfg(robot="g1_arms", objects={"object": ObjectCfg()}, ee_contact_with="box")
