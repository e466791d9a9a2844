"""Go2-class MJCF: structure, limits, config wiring, and a PD stand on a flat floor.

Plain MuJoCo on CPU; the floor is added here the way the framework composes scenes (MjSpec).
"""

from __future__ import annotations

import re

import mujoco
import numpy as np
import pytest

from contact_explicit.robots.robot_cfg import load_robot_cfg
from tests.robot_models import default_qpos, plain_model

LEGS = ("FL", "FR", "RL", "RR")
HIP_RANGE = (-1.0472, 1.0472)
THIGH_RANGE = {"F": (-1.5708, 3.4907), "R": (-0.5236, 4.5379)}
CALF_RANGE = (-2.7227, -0.83776)
TORQUE = {"hip": 23.7, "thigh": 23.7, "calf": 45.43}
DT = 0.005


@pytest.fixture(scope="module")
def cfg():
    return load_robot_cfg("go2")


@pytest.fixture(scope="module")
def model(cfg):
    return plain_model(cfg, DT)




def test_structure_and_mass(model):
    assert model.nu == 12
    assert model.njnt == 13
    root = model.joint("root").id
    assert model.jnt_type[root] == mujoco.mjtJoint.mjJNT_FREE
    assert model.jnt_bodyid[root] == model.body("base").id
    model.site("imu")
    assert 14.8 <= model.body_subtreemass[0] <= 15.4
    assert 6.8 <= model.body_mass[model.body("base").id] <= 7.0
    # Joint order is FL, FR, RL, RR x hip, thigh, calf, and actuators follow it.
    names = [f"{leg}_{part}" for leg in LEGS for part in ("hip", "thigh", "calf")]
    assert [model.joint(j).name for j in range(1, 13)] == [f"{n}_joint" for n in names]
    assert [model.actuator(a).name for a in range(12)] == names
    for a, n in enumerate(names):
        assert model.actuator_trnid[a, 0] == model.joint(f"{n}_joint").id


def test_joint_and_actuator_limits(model):
    for leg in LEGS:
        ranges = {"hip": HIP_RANGE, "thigh": THIGH_RANGE[leg[0]], "calf": CALF_RANGE}
        for part, rng in ranges.items():
            j = model.joint(f"{leg}_{part}_joint")
            a = model.actuator(f"{leg}_{part}")
            lim = TORQUE[part]
            assert model.jnt_limited[j.id] and np.allclose(j.range, rng)
            assert model.jnt_actfrclimited[j.id]
            assert np.allclose(model.jnt_actfrcrange[j.id], (-lim, lim))
            assert model.actuator_forcelimited[a.id] and model.actuator_ctrllimited[a.id]
            assert np.allclose(a.forcerange, (-lim, lim))
            assert np.allclose(a.ctrlrange, rng)
            assert a.gainprm[0] == pytest.approx(30.0)
            assert a.biasprm[1] == pytest.approx(-30.0) and a.biasprm[2] == pytest.approx(-0.5)
            assert model.dof_armature[model.jnt_dofadr[j.id]] == pytest.approx(0.01)


def test_cfg_matches_model(cfg, model):
    assert cfg.name == "go2" and cfg.base_body == "base"
    assert [ee.name for ee in cfg.end_effectors] == list(LEGS)
    for ee in cfg.end_effectors:
        g = model.geom(ee.geom)
        s = model.site(ee.site)
        assert model.geom_type[g.id] == mujoco.mjtGeom.mjGEOM_SPHERE
        assert model.geom_size[g.id, 0] == pytest.approx(0.022)
        calf = model.body(f"{ee.name}_calf").id
        assert model.geom_bodyid[g.id] == calf and model.site_bodyid[s.id] == calf
        assert np.allclose(g.pos, s.pos)
    for a in range(model.nu):
        joint = model.joint(model.actuator_trnid[a, 0]).name
        assert any(re.fullmatch(grp.joints, joint) for grp in cfg.actuators), joint


def test_pd_stand(cfg, model):
    data = mujoco.MjData(model)
    q0 = default_qpos(cfg, model)
    data.qpos[:3] = cfg.init_pos
    data.qpos[3:7] = cfg.init_quat
    data.qpos[7:] = q0
    data.ctrl[:] = q0  # actuators are in joint order
    floor = model.geom("floor").id
    robot_geoms = set(np.flatnonzero(model.geom_bodyid > 0))
    feet = {model.geom(f"{leg}_foot").id for leg in LEGS}
    for _ in range(int(2.0 / DT)):
        mujoco.mj_step(model, data)
        for c in data.contact[: data.ncon]:
            pair = {int(c.geom1), int(c.geom2)}
            assert not pair <= robot_geoms, "self-collision"
    base = model.body("base").id
    height = data.xpos[base][2]
    assert 0.25 <= height <= 0.33, height
    z_axis = data.xmat[base].reshape(3, 3)[:, 2]
    assert np.degrees(np.arccos(np.clip(z_axis[2], -1, 1))) < 10.0
    touching = set()
    for c in data.contact[: data.ncon]:
        pair = {int(c.geom1), int(c.geom2)}
        if floor in pair:
            other = (pair - {floor}).pop()
            assert other in feet, f"{model.geom(other).name} touches the floor"
            touching.add(other)
    assert touching == feet
