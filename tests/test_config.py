"""Configuration loading: every bad input names the bad value and the valid choices."""

from __future__ import annotations

from pathlib import Path

import pytest

from contact_explicit.tasks import list_tasks, load_task
from contact_explicit.utils.config import ConfigError, apply_overrides, load_yaml

REPO = Path(__file__).resolve().parents[1]


def test_tasks_are_registered():
    tasks = list_tasks()
    assert "Quadruped-Velocity" in tasks and "Quadruped-Velocity-Forward" in tasks


def test_variant_inherits_and_changes_only_its_commands():
    base, fwd = load_task("Quadruped-Velocity"), load_task("Quadruped-Velocity-Forward")
    assert fwd.env.commands["base_velocity"].params["lin_vel_x"] == [-0.65, 0.65]
    assert fwd.env.commands["base_velocity"].params["lin_vel_y"] == [0.0, 0.0]
    assert fwd.env.rewards.keys() == base.env.rewards.keys()


def test_unknown_task():
    with pytest.raises(ConfigError, match=r"unknown task 'Quadruped-Velocty'.*did you mean 'Quadruped-Velocity'.*valid:"):
        load_task("Quadruped-Velocty")


def test_unknown_config_key_in_override():
    with pytest.raises(ConfigError, match=r"unknown config key 'task.env.sim.dtt'.*did you mean 'dt'"):
        load_task("Quadruped-Velocity", ["env.sim.dtt=0.01"])


def test_override_through_a_missing_section():
    with pytest.raises(ConfigError, match=r"unknown config key 'env.simm' in override"):
        load_task("Quadruped-Velocity", ["env.simm.dt=0.01"])


def test_wrong_type():
    with pytest.raises(ConfigError, match=r"task.env.num_envs: expected an integer, got str 'many'"):
        load_task("Quadruped-Velocity", ["env.num_envs=many"])
    with pytest.raises(ConfigError, match=r"task.env.sim.dt: expected a number, got bool True"):
        load_task("Quadruped-Velocity", ["env.sim.dt=true"])


def test_unknown_term_function():
    with pytest.raises(ConfigError, match=r"unknown term function or class 'lin_vel_z_l3'.*did you mean 'lin_vel_z_l2'"):
        load_task("Quadruped-Velocity", ["env.rewards.lin_vel_z.func=lin_vel_z_l3"])


def test_literal_choice():
    with pytest.raises(ConfigError, match=r"invalid value 'sometimes'; valid: 'startup', 'reset', 'interval'"):
        load_task("Quadruped-Velocity", ["env.events.push.mode=sometimes"])


def test_optional_literal_choice():
    assert load_task("Quadruped-Velocity", ["agent.torch_compile_mode=default"]).agent.torch_compile_mode == "default"
    with pytest.raises(ConfigError, match=r"task.agent.torch_compile_mode: invalid value 'reduce-overhead'; "
                                          r"valid: 'default', 'max-autotune-no-cudagraphs' \(or null\)"):
        load_task("Quadruped-Velocity", ["agent.torch_compile_mode=reduce-overhead"])


def test_overrides_parse_yaml_values():
    data = apply_overrides({"a": {"b": 1}}, ["a.b=[1, 2]", "a.c=0.5"])
    assert data == {"a": {"b": [1, 2], "c": 0.5}}
    with pytest.raises(ConfigError, match="must have the form key.path=value"):
        apply_overrides({}, ["a.b"])


def test_base_chain(tmp_path):
    (tmp_path / "a.yaml").write_text("x: {y: 1, z: 2}\n")
    (tmp_path / "b.yaml").write_text("base: a.yaml\nx: {z: 3}\n")
    assert load_yaml(tmp_path / "b.yaml") == {"x": {"y": 1, "z": 3}}
    with pytest.raises(ConfigError, match="does not exist"):
        load_yaml(tmp_path / "missing.yaml")


def test_copy_of_takes_a_part_of_another_file_as_a_mappings_base(tmp_path):
    (tmp_path / "tasks").mkdir()
    (tmp_path / "tasks" / "a.yaml").write_text("x: {y: 1}\n")
    # The named file's own base chain counts: the copy is of what that file means.
    (tmp_path / "tasks" / "t.yaml").write_text("base: a.yaml\nenv: {obs: {policy: {terms: {p: 1, q: 2}, noise: true}}}\n")
    (tmp_path / "r.yaml").write_text(
        "env: {obs: {teacher: {copy_of: 'tasks/t.yaml#env.obs.policy', noise: false, terms: {q: 3}}}}\n")
    assert load_yaml(tmp_path / "r.yaml") == {"env": {"obs": {"teacher": {"terms": {"p": 1, "q": 3}, "noise": False}}}}
    for ref, error in [("tasks/t.yaml#x.y", r"copy_of 'tasks/t.yaml#x.y' names a int, not a mapping"),
                       ("tasks/t.yaml#env.obs.polcy", r"no key 'env.obs.polcy' in tasks/t.yaml \(did you mean 'policy'\?\)"),
                       ("tasks/t.yaml", r"copy_of must be 'FILE#dotted.key'.*got 'tasks/t.yaml'"),
                       ("tasks/none.yaml#x", r"none.yaml' does not exist")]:
        (tmp_path / "s.yaml").write_text(f"g: {{copy_of: '{ref}'}}\n")
        with pytest.raises(ConfigError, match=error):
            load_yaml(tmp_path / "s.yaml")


def test_copy_of_as_a_list_item_splices_another_files_list(tmp_path):
    (tmp_path / "a.yaml").write_text("groups: [{j: hip, kp: 1}, {j: knee, kp: 2}]\nmap: {j: arm}\n")
    (tmp_path / "b.yaml").write_text(
        "base: a.yaml\ngroups: [{j: elbow, kp: 3}, {copy_of: 'a.yaml#groups'}, {copy_of: 'a.yaml#map', kp: 4}]\n")
    assert load_yaml(tmp_path / "b.yaml")["groups"] == [
        {"j": "elbow", "kp": 3}, {"j": "hip", "kp": 1}, {"j": "knee", "kp": 2}, {"j": "arm", "kp": 4}]
    # A list has no keys to update: a mapping that copies one is refused.
    (tmp_path / "c.yaml").write_text("g: {copy_of: 'a.yaml#groups', kp: 4}\n")
    with pytest.raises(ConfigError, match=r"copy_of 'a.yaml#groups' names a list, which only a list item"):
        load_yaml(tmp_path / "c.yaml")


def test_a_yaml_file_in_the_overrides_merges_in_order(tmp_path):
    (tmp_path / "base.yaml").write_text("a: {c: 3}\n")
    (tmp_path / "recipe.yaml").write_text("base: base.yaml\na: {b: 2, d: {e: 4}}\n")
    recipe = str(tmp_path / "recipe.yaml")
    assert apply_overrides({"a": {"b": 1, "d": {"f": 5}}}, [recipe]) == {"a": {"b": 2, "c": 3, "d": {"e": 4, "f": 5}}}
    # Later arguments win, whichever kind they are.
    assert apply_overrides({"a": {"b": 1}}, [recipe, "a.b=7"])["a"]["b"] == 7
    assert apply_overrides({"a": {"b": 1}}, ["a.b=7", recipe])["a"]["b"] == 2
    with pytest.raises(ConfigError, match=r"config file '.*nothere.yaml' does not exist"):
        apply_overrides({}, [str(tmp_path / "nothere.yaml")])
    with pytest.raises(ConfigError, match="or be a path to a YAML file"):
        apply_overrides({}, ["recipe.json"])


def test_a_recipe_with_an_unknown_key_is_reported_like_an_override(tmp_path):
    (tmp_path / "bad.yaml").write_text("env: {sim: {dtt: 0.01}}\n")
    with pytest.raises(ConfigError, match=r"unknown config key 'task.env.sim.dtt'.*did you mean 'dt'"):
        load_task("Quadruped-Velocity", [str(tmp_path / "bad.yaml")])


def test_the_lift_recipe_is_what_the_lifting_checkpoint_was_trained_with():
    """Ground truth: the resolved configuration the checkpoint carries, from the key=value
    overrides its runs were given. Only the run length and save interval may differ."""
    import torch

    from contact_explicit.utils.config import config_changes, to_dict

    ckpt = torch.load(REPO / "checkpoints/Humanoid-Bimanual-crot1-it5742.pt", map_location="cpu", weights_only=False)
    recipe = load_task("Humanoid-Bimanual", [str(REPO / "cfg/recipes/bimanual_lift.yaml")])
    changes = config_changes(ckpt["infos"]["task_cfg"], to_dict(recipe))
    assert {key for key, _, _ in changes} == {"agent.max_iterations", "agent.save_interval"}, changes
    # Its ancestors had the pose term's rotation scale lower: 0.6 up to iteration 4219, 0.3 up to 3534.
    for name, c_rot in (("crot-it4219", 0.6), ("bonus-it3534", 0.3)):
        older = torch.load(REPO / f"checkpoints/Humanoid-Bimanual-{name}.pt", map_location="cpu", weights_only=False)
        assert [(k, a, b) for k, a, b in config_changes(older["infos"]["task_cfg"], to_dict(recipe))
                if k.startswith("env.")] == [("env.rewards.object_pose.params.c_rot", c_rot, 1.0)]
    # Without the recipe the task differs in the robot, the arms' gravity compensation, the held
    # starts and the rewards.
    plain = {key for key, _, _ in config_changes(ckpt["infos"]["task_cfg"], to_dict(load_task("Humanoid-Bimanual")))}
    assert {"env.scene.robot", "env.actions.arms.params.gravity_compensation",
            "env.events.hands_on_object.params.fraction", "env.rewards.goal_bonus.weight"} <= plain
    arms = load_task("Humanoid-Bimanual", [str(REPO / "cfg/recipes/g1_damped_arms.yaml")])
    assert arms.env.scene.robot == "g1_arms_damped" and arms.env.actions["arms"].params["gravity_compensation"] is True
    assert arms.env.events["hands_on_object"].params["fraction"] == 0.0


def test_unknown_robot():
    with pytest.raises(ConfigError, match=r"unknown robot 'go3'; valid: .*go2"):
        from contact_explicit.robots.robot_cfg import load_robot_cfg

        load_robot_cfg("go3")


def test_config_changes_lists_every_differing_leaf():
    from contact_explicit.utils.config import MISSING, config_changes

    old = {"a": 1, "b": {"c": [1, 2], "d": "x"}, "gone": 3}
    new = {"a": 1, "b": {"c": (1, 2), "d": "y", "e": None}}
    assert config_changes(old, new) == [("b.d", "x", "y"), ("b.e", MISSING, None), ("gone", 3, MISSING)]
    assert config_changes(old, old) == []
    # A field added since an old config was saved, empty by default, sets nothing: no change.
    assert config_changes({"a": 1}, {"a": 1, "teacher": {}}) == []
    assert config_changes({"a": 1}, {"a": 1, "teacher": {"x": 1}}) == [("teacher", MISSING, {"x": 1})]


def test_the_readmes_task_example_builds_and_rewards(tmp_path, monkeypatch):
    """The README's "Writing a task" example, as written there: its term module and task file."""
    import re
    import sys

    import torch

    from contact_explicit.rl.runner import make_env

    readme = (REPO / "README.md").read_text()
    section = readme.split("## Writing a task", 1)[1].split("\n## ", 1)[0]
    code = re.search(r"```python\n# my_terms.py\n(.*?)```", section, re.S).group(1)
    task_yaml = re.search(r"```yaml\n# cfg/tasks/quadruped_trot_high.yaml\n(.*?)```", section, re.S).group(1)
    (tmp_path / "my_terms.py").write_text(code)
    # The file would sit in cfg/tasks/; here it names its base by the full path.
    task_yaml = task_yaml.replace("base: quadruped_trot.yaml", f"base: {REPO / 'cfg/tasks/quadruped_trot.yaml'}")
    (tmp_path / "quadruped_trot_high.yaml").write_text(task_yaml)
    monkeypatch.syspath_prepend(str(tmp_path))
    sys.modules.pop("my_terms", None)
    task = load_task(str(tmp_path / "quadruped_trot_high.yaml"), ["env.num_envs=2"])
    assert task.name == "Quadruped-Trot-High" and "joint_deviation" not in task.env.rewards
    env = make_env(task, device="cpu", verbose=False)
    env.reset()
    env.step(torch.zeros(2, env.num_actions))
    assert "swing_height" in env.reward_manager.cfgs and "joint_deviation" not in env.reward_manager.cfgs
    term = sys.modules["my_terms"].feet_height_in_swing(env, 0.08)
    assert term.shape == (2,) and ((term >= 0) & (term <= 1)).all()
