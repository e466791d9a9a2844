"""G1-class MJCF: structure, limits, config wiring (whole-body and bimanual), and PD stands.

Plain MuJoCo on CPU; the floor is added here the way the framework composes scenes (MjSpec),
and the robot YAML's gains are written into the position actuators as the framework does.
"""

from __future__ import annotations

import re

import mujoco
import numpy as np
import pytest

from contact_explicit.robots.robot_cfg import load_robot_cfg
from tests.robot_models import default_qpos, plain_model

DT = 0.005
SIDES = ("left", "right")
LEG = ("hip_pitch", "hip_roll", "hip_yaw", "knee", "ankle_pitch", "ankle_roll")
WAIST = ("waist_yaw", "waist_roll", "waist_pitch")
ARM = ("shoulder_pitch", "shoulder_roll", "shoulder_yaw", "elbow", "wrist_roll", "wrist_pitch", "wrist_yaw")
#: Actuator (= joint minus "_joint") names in model order: left leg, right leg, waist, left arm, right arm.
NAMES = ([f"{s}_{p}" for s in SIDES for p in LEG] + list(WAIST)
         + [f"{s}_{p}" for s in SIDES for p in ARM])

# Left-side ranges (rad) and torque limits (N m); right roll ranges are mirrored.
RANGE = {
    "hip_pitch": (-2.53, 2.88), "hip_roll": (-0.52, 2.97), "hip_yaw": (-2.76, 2.76),
    "knee": (-0.087, 2.88), "ankle_pitch": (-0.87, 0.52), "ankle_roll": (-0.26, 0.26),
    "waist_yaw": (-2.618, 2.618), "waist_roll": (-0.52, 0.52), "waist_pitch": (-0.52, 0.52),
    "wrist_pitch": (-1.614, 1.614), "wrist_yaw": (-1.614, 1.614),
}
MIRRORED = ("hip_roll", "shoulder_roll")
TORQUE = {
    "hip_pitch": 88, "hip_roll": 139, "hip_yaw": 88, "knee": 139, "ankle_pitch": 50, "ankle_roll": 50,
    "waist_yaw": 88, "waist_roll": 50, "waist_pitch": 50,
    "shoulder_pitch": 25, "shoulder_roll": 25, "shoulder_yaw": 25, "elbow": 25, "wrist_roll": 25,
    "wrist_pitch": 5, "wrist_yaw": 5,
}
PRIMITIVES = {int(mujoco.mjtGeom.mjGEOM_SPHERE), int(mujoco.mjtGeom.mjGEOM_CAPSULE), int(mujoco.mjtGeom.mjGEOM_BOX)}


def _part(name: str) -> str:
    return name.removeprefix("left_").removeprefix("right_")


def _compile(cfg, gains: bool = True) -> mujoco.MjModel:
    return plain_model(cfg, DT, gains)




@pytest.fixture(scope="module", params=["g1", "g1_arms"])
def cfg(request):
    return load_robot_cfg(request.param)


@pytest.fixture(scope="module")
def model():
    return _compile(load_robot_cfg("g1"), gains=False)


def test_structure_and_mass(model):
    assert model.nu == 29
    assert model.njnt == 30
    root = model.joint("root").id
    assert model.jnt_type[root] == mujoco.mjtJoint.mjJNT_FREE
    assert model.jnt_bodyid[root] == model.body("pelvis").id
    assert all(model.jnt_type[j] == mujoco.mjtJoint.mjJNT_HINGE for j in range(1, model.njnt))
    model.site("imu")
    assert model.site_bodyid[model.site("imu").id] == model.body("pelvis").id
    assert 32.0 <= model.body_subtreemass[0] <= 37.0
    assert np.all(model.body_mass[1:] > 0)
    assert [model.joint(j).name for j in range(1, 30)] == [f"{n}_joint" for n in NAMES]
    assert [model.actuator(a).name for a in range(29)] == NAMES
    for a, n in enumerate(NAMES):
        assert model.actuator_trnid[a, 0] == model.joint(f"{n}_joint").id


def test_geoms(model):
    robot = np.flatnonzero(model.geom_bodyid > 0)
    collision = [g for g in robot if model.geom_contype[g] or model.geom_conaffinity[g]]
    assert 10 <= len(collision) <= 16  # modest, for mujoco-warp
    for g in collision:
        assert int(model.geom_type[g]) in PRIMITIVES, model.geom(g).name
        assert model.geom_contype[g] == 1 and model.geom_conaffinity[g] == 0, model.geom(g).name
    for side in SIDES:
        foot = model.geom(f"{side}_foot")
        assert model.geom_type[foot.id] == mujoco.mjtGeom.mjGEOM_BOX
        sole = model.site(f"{side}_foot")
        assert model.site_bodyid[sole.id] == model.geom_bodyid[foot.id]
        assert np.allclose(sole.pos, foot.pos - [0, 0, foot.size[2]])  # sole centre
        hand = model.geom(f"{side}_hand")
        assert model.geom_type[hand.id] == mujoco.mjtGeom.mjGEOM_SPHERE
        assert 0.03 <= hand.size[0] <= 0.04
        site = model.site(f"{side}_hand")
        assert model.site_bodyid[site.id] == model.geom_bodyid[hand.id] and np.allclose(site.pos, hand.pos)
    # The floor keeps MuJoCo's defaults (the robot's defaults live in a childclass).
    floor = model.geom("floor")
    assert model.geom_condim[floor.id] == 3 and np.allclose(floor.friction, [1.0, 0.005, 0.0001])


def test_joint_and_actuator_limits(model):
    for n in NAMES:
        part = _part(n)
        j = model.joint(f"{n}_joint")
        a = model.actuator(n)
        lim = TORQUE[part]
        assert model.jnt_limited[j.id] and model.jnt_actfrclimited[j.id]
        assert np.allclose(model.jnt_actfrcrange[j.id], (-lim, lim))
        assert model.actuator_forcelimited[a.id] and model.actuator_ctrllimited[a.id]
        assert np.allclose(a.forcerange, (-lim, lim)), n
        assert np.allclose(a.ctrlrange, j.range), n
        if part in RANGE:
            lo, hi = RANGE[part]
            expect = (-hi, -lo) if n.startswith("right_") and part in MIRRORED else (lo, hi)
            assert np.allclose(j.range, expect), n
        if part in MIRRORED:
            left, right = model.joint(f"left_{part}_joint").range, model.joint(f"right_{part}_joint").range
            assert np.allclose(right, -left[::-1])
        assert model.dof_armature[model.jnt_dofadr[j.id]] > 0


def test_knee_to_ankle(model):
    data = mujoco.MjData(model)
    data.qpos[3] = 1.0
    mujoco.mj_kinematics(model, data)
    for side in SIDES:
        knee = data.xanchor[model.joint(f"{side}_knee_joint").id]
        ankle = data.xanchor[model.joint(f"{side}_ankle_pitch_joint").id]
        assert np.linalg.norm(knee - ankle) == pytest.approx(0.30)


def test_cfg_matches_model(cfg):
    m = _compile(cfg)
    assert cfg.base_body == "pelvis" and cfg.mjcf_path.name == "g1.xml"
    expect = ["LF", "RF", "LH", "RH"] if cfg.name == "g1" else ["LH", "RH"]
    assert [ee.name for ee in cfg.end_effectors] == expect
    for ee in cfg.end_effectors:
        g, s = m.geom(ee.geom), m.site(ee.site)
        assert m.geom_bodyid[g.id] == m.site_bodyid[s.id]
    for a in range(m.nu):
        joint = m.joint(m.actuator_trnid[a, 0]).name
        group = next((grp for grp in cfg.actuators if re.fullmatch(grp.joints, joint)), None)
        assert group is not None, joint
        assert m.actuator_gainprm[a, 0] == pytest.approx(group.kp)
        assert m.actuator_biasprm[a, 2] == pytest.approx(-group.kd)
    # Default pose inside the joint ranges.
    q = default_qpos(cfg, m)
    lo, hi = m.jnt_range[1:, 0], m.jnt_range[1:, 1]
    assert np.all((lo <= q) & (q <= hi))


def test_arm_gains_from_armature():
    """Bimanual arm gains: kp = armature w^2, kd = 2 armature w, w = 2 pi 10 rad/s."""
    cfg = load_robot_cfg("g1_arms")
    m = _compile(cfg)
    w = 2 * np.pi * 10
    for side in SIDES:
        for part in ARM:
            j = m.joint(f"{side}_{part}_joint")
            a = m.actuator(f"{side}_{part}")
            arm = m.dof_armature[m.jnt_dofadr[j.id]]
            assert a.gainprm[0] == pytest.approx(arm * w**2, rel=1e-3)
            assert -a.biasprm[2] == pytest.approx(2 * arm * w, rel=1e-3)
    # Legs and waist are held stiffer than the arms.
    for n in NAMES:
        if _part(n) not in ARM:
            assert m.actuator(n).gainprm[0] >= 100.0



def test_damped_arms_are_critically_damped_on_their_own_inertia():
    """g1_arms_damped: kd = 2 sqrt(kp M_ii) on the joint-space inertia at the default pose (damping
    ratio 1 within 15%), where g1_arms' rotor-only kd leaves the shoulders ringing (ratio < 0.2);
    everything else is g1_arms'."""
    base, damped = load_robot_cfg("g1_arms"), load_robot_cfg("g1_arms_damped")
    m = _compile(damped)
    data = mujoco.MjData(m)
    data.qpos[3] = 1.0
    data.qpos[7:] = default_qpos(damped, m)
    mujoco.mj_forward(m, data)
    inertia = np.zeros((m.nv, m.nv))
    mujoco.mj_fullM(m, data, inertia)
    m_base = _compile(base)
    for side in SIDES:
        for part in ARM:
            dof = m.jnt_dofadr[m.joint(f"{side}_{part}_joint").id]
            kp, kd = m.actuator(f"{side}_{part}").gainprm[0], -m.actuator(f"{side}_{part}").biasprm[2]
            assert kp == m_base.actuator(f"{side}_{part}").gainprm[0]
            ratio = kd / (2 * np.sqrt(kp * inertia[dof, dof]))
            assert 0.85 <= ratio <= 1.15, (side, part, ratio)
            if part.startswith("shoulder_p") or part.startswith("shoulder_r"):
                kd_base = -m_base.actuator(f"{side}_{part}").biasprm[2]
                assert kd_base / (2 * np.sqrt(kp * inertia[dof, dof])) < 0.2
    legs = [n for n in NAMES if _part(n) not in ARM]
    for n in legs:
        assert np.allclose(m.actuator(n).gainprm[:3], m_base.actuator(n).gainprm[:3])
        assert np.allclose(m.actuator(n).biasprm[:3], m_base.actuator(n).biasprm[:3])
    assert (damped.init_pos, damped.default_joint_pos, damped.end_effectors, damped.integrator) == \
        (base.init_pos, base.default_joint_pos, base.end_effectors, base.integrator)


def test_a_checkpoints_robot_record_compares_gains_joint_by_joint():
    """g1_arms_damped splices g1_arms' leg groups in where checkpoints trained on it recorded them
    restated: the same gains on every joint, so no change; a gain changed names its joints."""
    from contact_explicit.robots.robot_cfg import ActuatorGroupCfg, joint_gains, record_changes, robot_record
    from contact_explicit.utils.config import to_dict

    base, damped = load_robot_cfg("g1_arms"), load_robot_cfg("g1_arms_damped")
    # g1_arms' leg and waist groups, then g1_arms_damped's arm groups: as the YAML once listed them.
    restated = [*base.actuators[:5], *damped.actuators[:5]]
    assert [g.joints for g in restated] != [g.joints for g in damped.actuators]
    assert joint_gains(damped, restated) == joint_gains(damped)
    old = {**robot_record(damped), "actuators": [to_dict(g) for g in restated]}
    del old["joint_gains"]  # a record from before joint gains were recorded
    assert record_changes(old, damped) == []
    assert record_changes(robot_record(damped), damped) == []
    changed = [ActuatorGroupCfg(joints="left_elbow_joint", kp=14.212, kd=0.9, armature=0.0036), *damped.actuators]
    old = {**robot_record(damped), "joint_gains": joint_gains(damped, changed)}
    assert record_changes(old, damped) == [("robot.joint_gains.kd (left_elbow_joint)", 0.9, 1.5)]
    names = record_changes(robot_record(damped), base)
    assert ("robot.joint_gains.kd (left_shoulder_yaw_joint, right_shoulder_yaw_joint)", 1.2, 0.4524) in names
    assert ("robot.name", "g1_arms_damped", "g1_arms") in names


def _stand(cfg, seconds: float = 3.0):
    m = _compile(cfg)
    data = mujoco.MjData(m)
    q0 = default_qpos(cfg, m)
    data.qpos[:3] = cfg.init_pos
    data.qpos[3:7] = cfg.init_quat
    data.qpos[7:] = q0
    data.ctrl[:] = q0  # actuators are in joint order
    robot_geoms = set(np.flatnonzero(m.geom_bodyid > 0))
    budget = [0, 0]
    for i in range(int(seconds / DT)):
        mujoco.mj_step(m, data)
        for c in data.contact[: data.ncon]:
            assert not {int(c.geom1), int(c.geom2)} <= robot_geoms, "self-collision"
        if i * DT > 1.0:
            budget = [max(budget[0], data.ncon), max(budget[1], data.nefc)]
    return m, data, budget


def test_pd_stand(cfg):
    m, data, (ncon, nefc) = _stand(cfg)
    pelvis = m.body("pelvis").id
    height = data.xpos[pelvis][2]
    assert 0.70 <= height <= 0.82, height
    z_axis = data.xmat[pelvis].reshape(3, 3)[:, 2]
    assert np.degrees(np.arccos(np.clip(z_axis[2], -1, 1))) < 10.0
    floor = m.geom("floor").id
    feet = {m.geom(f"{side}_foot").id for side in SIDES}
    touching = set()
    for c in data.contact[: data.ncon]:
        pair = {int(c.geom1), int(c.geom2)}
        if floor in pair:
            other = (pair - {floor}).pop()
            assert other in feet, f"{m.geom(other).name} touches the floor"
            touching.add(other)
    assert touching == feet
    # The budget documented in g1.yaml: 4 box corners per foot, 4 pyramidal rows each.
    assert ncon <= 8 and nefc <= 32, (ncon, nefc)
    if cfg.name == "g1_arms":  # hands stay in front of the torso at table height under PD
        for side in SIDES:
            hand = data.site_xpos[m.site(f"{side}_hand").id]
            assert hand[0] > data.xpos[pelvis][0] + 0.15, hand
            assert 0.65 <= hand[2] <= 0.95, hand


def test_arms_pose_hands_in_front():
    """At the bimanual default pose (soles on the ground) the hands are in front at table height."""
    cfg = load_robot_cfg("g1_arms")
    m = _compile(cfg)
    data = mujoco.MjData(m)
    data.qpos[3] = 1.0
    data.qpos[7:] = default_qpos(cfg, m)
    mujoco.mj_kinematics(m, data)
    sole = data.site_xpos[m.site("left_foot").id][2]
    data.qpos[2] -= sole  # qpos starts at qpos0 (the body's pos in the MJCF)
    mujoco.mj_kinematics(m, data)
    pelvis = data.xpos[m.body("pelvis").id]
    # Spawned with the soles just above the ground (no drop onto the stand, no penetration).
    assert 0.75 <= pelvis[2] <= 0.82 and 0.0 < cfg.init_pos[2] - pelvis[2] < 0.005
    hands = [data.site_xpos[m.site(f"{side}_hand").id] for side in SIDES]
    for hand in hands:
        assert hand[0] > pelvis[0] + 0.15
        assert 0.65 <= hand[2] <= 0.95
    # A 0.2 m box fits between the hand spheres.
    gap = hands[0][1] - hands[1][1] - 2 * m.geom_size[m.geom("left_hand").id, 0]
    assert gap >= 0.2


def test_fallen_budget_exceeds_warp_default():
    """Lying on the floor the robot needs more than mujoco-warp's default 64 constraint rows; the
    scene-sized budget (2 contacts per collision geom, 4 rows per contact) covers it."""
    cfg = load_robot_cfg("g1")
    m = _compile(cfg)
    data = mujoco.MjData(m)
    q0 = default_qpos(cfg, m)
    data.qpos[:3] = cfg.init_pos
    data.qpos[3] = 1.0
    data.qpos[7:] = q0
    data.ctrl[:] = q0
    pelvis = m.body("pelvis").id
    ncon = nefc = 0
    for i in range(int(2.0 / DT)):
        data.xfrc_applied[pelvis, 0] = -150.0 if 100 <= i < 140 else 0.0  # push it over backwards
        mujoco.mj_step(m, data)
        ncon, nefc = max(ncon, data.ncon), max(nefc, data.nefc)
    assert data.xpos[pelvis][2] < 0.3  # it did fall
    collision = int(np.sum((m.geom_bodyid > 0) & ((m.geom_contype | m.geom_conaffinity) > 0)))
    assert nefc > 64
    assert ncon <= 2 * collision and nefc <= 4 * 2 * collision
