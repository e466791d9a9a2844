"""Where a bimanual policy's hands go while neither touches the object, and how far its base drifts.

For telling why the standing robot, whose legs only hold their pose, falls with an object it never
trained on. Over the steps with both hands off the object it gives quantiles of:
- the hands' farthest reach to the side: the larger |y| of the two hand sites, in m, with the
  robot starting at y = 0;
- their highest point: the larger z of the two.
Over the steps with both hands on the object it gives quantiles of their press: the downward force
both exert through those contacts, in N (world frame, summed over the hands, upward pushes counted
as 0). A grip that carries the object up presses 0; one that pins it onto the table presses more
than its weight.

Over all steps it gives the base's farthest drift from where it started, in x (negative: backwards,
away from the table) and in height, and the falls (the ``robot_fell`` termination) per ended
episode. For every fall it also gives the state ``--lookback`` steps before it: the base's height,
whether both hands were off the object, and their reach to the side and their highest point. The policy is deterministic and its observations are noise-free, as in play.py.

    python benchmarks/hand_spread.py --checkpoint checkpoints/Humanoid-Bimanual.pt --device cpu \\
        "env.commands.object_pose.params.tasks=[reorient]" \\
        [env.scene.objects.object.shape=cylinder "env.scene.objects.object.size=[0.1,0.23]"]
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import torch

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

#: Quantiles reported for the hands' reach.
QUANTILES = (0.1, 0.5, 0.9, 0.99)


def quantiles(values: torch.Tensor) -> dict[str, float]:
    """``QUANTILES`` of ``values`` (n,), keyed "q10", "q50", ...; NaN for no values."""
    if values.numel() == 0:
        return {f"q{round(100 * q)}": float("nan") for q in QUANTILES}
    qs = torch.quantile(values.float(), torch.tensor(QUANTILES, device=values.device))
    return {f"q{round(100 * q)}": float(v) for q, v in zip(QUANTILES, qs)}


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--checkpoint", required=True, help="a bimanual checkpoint")
    p.add_argument("--task", default="Humanoid-Bimanual")
    p.add_argument("--num_envs", type=int, default=32)
    p.add_argument("--steps", type=int, default=400, help="env steps to roll out (default 400, 8 s)")
    p.add_argument("--skip", type=int, default=50, help="first steps left out of the hand quantiles (default 50)")
    p.add_argument("--lookback", type=int, default=40, help="steps before each fall to report (default 40)")
    p.add_argument("--seed", type=int, default=None, help="random seed (default: the task's)")
    p.add_argument("--device", default="cpu")
    p.add_argument("--json", default=None, metavar="FILE", help="also write the figures to FILE")
    p.add_argument("overrides", nargs="*", help="config overrides key=value")
    args = p.parse_args(argv)

    from contact_explicit.mdp import ee_downward_force
    from contact_explicit.rl.runner import load_for_rollout
    from contact_explicit.utils.config import ConfigError
    from contact_explicit.utils.io import write_json

    try:
        _, env, policy = load_for_rollout(args.task, args.overrides, args.checkpoint, args.num_envs, args.device,
                                          seed=args.seed)
    except ConfigError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    robot = env.robot
    obs = env.reset()
    policy.reset()   # no hidden state from the load's dummy step
    start = robot.root_pos_w.clone()                        # (num_envs, 3): every reset starts here
    side, up, press = [], [], []
    drift = torch.zeros(env.num_envs, 3, device=env.device)  # most negative x, z change per env
    falls = torch.zeros((), device=env.device)
    ended = torch.zeros((), device=env.device)
    # The last `lookback` steps, (lookback, num_envs, 4): base height, both hands off, side, top.
    K = args.lookback
    recent = torch.zeros(K, env.num_envs, 4, device=env.device)
    before_falls = []
    with torch.inference_mode():
        for t in range(args.steps):
            obs, _, dones, _ = env.step(policy(obs))
            policy.reset(dones)
            fell = env.termination_manager.term_dones["robot_fell"]
            falls += fell.sum()
            ended += dones.sum()
            if t >= K:
                before_falls.append(recent[t % K][fell])   # the slot written K steps ago
            # A fallen env is already reset here; its fall shows in the steps before.
            drift = torch.minimum(drift, robot.root_pos_w - start)
            off = ~robot.ee_contact.any(dim=1)
            reach, top = robot.ee_pos_w[:, :, 1].abs().amax(dim=1), robot.ee_pos_w[:, :, 2].amax(dim=1)
            recent[t % K] = torch.stack([robot.root_pos_w[:, 2], off.float(), reach, top], dim=1)
            if t >= args.skip:
                side.append(reach[off])
                up.append(top[off])
                on = robot.ee_contact.all(dim=1)
                press.append(ee_downward_force(env)[on])
    side_all, up_all, press_all = torch.cat(side), torch.cat(up), torch.cat(press)
    before = torch.cat(before_falls) if before_falls else torch.zeros(0, 4, device=env.device)   # (falls, 4)
    result = {"checkpoint": str(args.checkpoint), "task": args.task, "num_envs": args.num_envs, "steps": args.steps,
              "overrides": args.overrides, "hands_off_samples": int(side_all.numel()),
              "hand_side_m": quantiles(side_all), "hand_top_m": quantiles(up_all),
              "hands_on_samples": int(press_all.numel()), "press_down_n": quantiles(press_all),
              "base_back_m_min": float(drift[:, 0].min()), "base_back_m_q01": float(torch.quantile(drift[:, 0], 0.01)),
              "base_drop_m_min": float(drift[:, 2].min()),
              "falls": int(falls), "episodes_ended": int(ended),
              "fall_rate": float(falls / ended) if int(ended) else float("nan"),
              "lookback_steps": K, "falls_looked_back": int(before.shape[0]),
              "before_fall_base_height_m": quantiles(before[:, 0]),
              "before_fall_hands_off_share": float(before[:, 1].mean()) if before.numel() else float("nan"),
              "before_fall_hand_side_m": quantiles(before[:, 2]), "before_fall_hand_top_m": quantiles(before[:, 3])}
    fmt = lambda q: " / ".join(f"{v:.3f}" for v in q.values())   # noqa: E731
    print(f"both hands off the object: {result['hands_off_samples']} env-steps")
    print(f"  hands' reach to the side |y| (m), q10 / q50 / q90 / q99: {fmt(result['hand_side_m'])}")
    print(f"  hands' highest point z (m),       q10 / q50 / q90 / q99: {fmt(result['hand_top_m'])}")
    print(f"both hands on the object: {result['hands_on_samples']} env-steps; their press down (N), "
          f"q10 / q50 / q90 / q99: {fmt(result['press_down_n'])}")
    print(f"base: farthest back {result['base_back_m_min']:+.3f} m, lowest {result['base_drop_m_min']:+.3f} m "
          f"from its start; falls {result['falls']} of {result['episodes_ended']} ended episodes")
    if before.numel():
        print(f"{K} steps before each of {result['falls_looked_back']} falls: both hands off the object in "
              f"{result['before_fall_hands_off_share']:.0%}; base height {fmt(result['before_fall_base_height_m'])}; "
              f"hands' side {fmt(result['before_fall_hand_side_m'])}, top {fmt(result['before_fall_hand_top_m'])} m")
    if args.json:
        write_json(args.json, result)
        print(f"wrote {args.json}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
