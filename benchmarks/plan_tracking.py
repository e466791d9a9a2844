"""How a contact-goal policy follows its plan over time: every ``--every`` steps, the mean distance
of feet to their footholds while wanted and touching, and of the base to the footholds' centre
(the quantity the progress rule limits), of the base yaw to the plan's reference yaw, the mean
plan row reached, and the contact-plan deviation split into its two kinds: a foot in the air that
the plan wants down ("missing") and a foot down that the plan wants in the air ("extra"). At the
end, the deviation by step of the contact command (steps since the plan last advanced): a lag at
each switch shows as deviation in the first steps; and what the feet do over the swing commands
(I_1 = 0) that ended with the plan moving on: touched down after the first ``--settle`` steps,
touched down and lifted again before the switch (a "tap"), down at the switch, or still down at
the command's first step (a late lift-off).

    python benchmarks/plan_tracking.py --task Quadruped-MultiGait --checkpoint checkpoints/Quadruped-MultiGait.pt
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import torch

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))


class CommandClock:
    """Steps taken so far under each env's current contact command (step 0: the first env step
    under it), for the profiles below."""

    def __init__(self, num_envs: int, device: str | torch.device = "cpu"):
        self.step = torch.zeros(num_envs, dtype=torch.long, device=device)
        """(num_envs,) long."""

    def _tick(self, advanced: torch.Tensor, reset: torch.Tensor) -> None:
        """After a step: a command that moved on, or an env reset, starts again at 0."""
        self.step = torch.where(advanced | reset, torch.zeros_like(self.step), self.step + 1)


class CommandStepProfile(CommandClock):
    """Contact-plan deviation (share of end-effectors whose contact differs from I_1) by step of
    the contact command: step 0 is the first env step taken under a command, steps from
    ``max_step`` on are pooled."""

    def __init__(self, num_envs: int, max_step: int = 30, device: str | torch.device = "cpu"):
        super().__init__(num_envs, device)
        self.max_step = max_step
        self.deviation_sum = torch.zeros(max_step + 1, device=device)
        self.count = torch.zeros(max_step + 1, device=device)

    def update(self, wanted: torch.Tensor, contact: torch.Tensor, advanced: torch.Tensor, reset: torch.Tensor) -> None:
        """One env step: ``wanted`` I_1 it was taken under and ``contact`` after it, (num_envs,
        num_ee) bool; ``advanced``: the plan moved on in the step, ``reset``: the env was reset in
        it (its step is not counted: it acted on the previous episode's goals), (num_envs,) bool."""
        live = ~reset
        k = self.step.clamp(max=self.max_step)[live]
        self.deviation_sum.index_add_(0, k, (wanted != contact).float().mean(dim=1)[live])
        self.count.index_add_(0, k, torch.ones_like(k, dtype=torch.float))
        self._tick(advanced, reset)

    def result(self) -> tuple[torch.Tensor, torch.Tensor]:
        """Mean deviation per step and each step's share of all counted steps, (max_step + 1,) each."""
        return self.deviation_sum / self.count.clamp(min=1), self.count / self.count.sum().clamp(min=1)


class SwingProfile(CommandClock):
    """What each foot does over a swing command (I_1 = 0), counted over the swing commands that
    ended with the plan moving on (a command cut by a reset is dropped).

    Per command and foot: ``touched``, contact at some step from ``settle`` on; ``tapped``, a
    contact there that ended before the switch (down, then up again while the plan still wants
    the foot in the air); ``down_at_switch``, contact at the command's last step; ``late_lift``,
    contact at its first step (the foot has not left the ground yet)."""

    KINDS = ("touched", "tapped", "down_at_switch", "late_lift")

    def __init__(self, num_envs: int, num_ee: int, settle: int = 2, device: str | torch.device = "cpu"):
        super().__init__(num_envs, device)
        self.settle = settle
        self.flags = {k: torch.zeros(num_envs, num_ee, dtype=torch.bool, device=device)
                      for k in ("touched", "tapped", "late_lift")}
        """Per env and foot, what the current command has seen so far, (num_envs, num_ee) bool each."""
        self.counts = {k: 0 for k in self.KINDS}
        self.commands = 0

    def update(self, wanted: torch.Tensor, contact: torch.Tensor, advanced: torch.Tensor, reset: torch.Tensor) -> None:
        """One env step, arguments as :meth:`CommandStepProfile.update`."""
        swing = ~wanted
        late = (self.step >= self.settle)[:, None] & swing
        f = self.flags
        f["tapped"] |= late & f["touched"] & ~contact     # up again after a touch-down
        f["touched"] |= late & contact
        f["late_lift"] |= (self.step == 0)[:, None] & swing & contact
        ended = (advanced & ~reset)[:, None] & swing
        self.commands += int(ended.sum())
        for k in ("touched", "tapped", "late_lift"):
            self.counts[k] += int((f[k] & ended).sum())
        self.counts["down_at_switch"] += int((contact & ended).sum())
        restart = (advanced | reset)[:, None]
        for v in f.values():
            v &= ~restart
        self._tick(advanced, reset)

    def result(self) -> dict[str, float]:
        """Share of the counted swing commands (per foot) of each kind, and their number."""
        n = max(self.commands, 1)
        return {**{k: v / n for k, v in self.counts.items()}, "swing_commands": self.commands}


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--task", default="Quadruped-MultiGait")
    p.add_argument("--checkpoint", required=True)
    p.add_argument("--num_envs", type=int, default=64)
    p.add_argument("--steps", type=int, default=400)
    p.add_argument("--every", type=int, default=50, help="steps per printed line")
    p.add_argument("--settle", type=int, default=2, help="first steps of a swing command a contact counts as a late lift-off, not a touch")
    p.add_argument("--device", default="auto")
    p.add_argument("overrides", nargs="*", help="config overrides: key.path=value, or a YAML file of settings (cfg/recipes/)")
    args = p.parse_args(argv)

    from contact_explicit.mdp.commands import ContactGoalCommand
    from contact_explicit.rl.runner import load_for_rollout
    from contact_explicit.utils.config import ConfigError
    from contact_explicit.utils.math import yaw_from_quat

    try:
        _, env, policy = load_for_rollout(args.task, args.overrides, args.checkpoint, args.num_envs, args.device)
        g = env.command_manager.find(ContactGoalCommand)
    except (ConfigError, LookupError) as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    robot = env.robot
    obs = env.reset()
    policy.reset()
    err_sum = err_n = centre_sum = yaw_sum = missing_sum = extra_sum = 0.0
    profile = CommandStepProfile(env.num_envs, device=env.device)
    swings = SwingProfile(env.num_envs, robot.num_ee, settle=args.settle, device=env.device)
    with torch.inference_mode():
        for t in range(1, args.steps + 1):
            wanted, location, row = g.indicator.clone(), g.location.clone(), g.row.clone()
            centre = location[..., :2].mean(dim=1)
            obs, _, dones, _ = env.step(policy(obs))
            policy.reset(dones)
            contact = robot.ee_contact
            both = wanted & contact
            missing_sum += float((wanted & ~contact).float().mean())
            extra_sum += float((~wanted & contact).float().mean())
            profile.update(wanted, contact, advanced=g.row != row, reset=dones.bool())
            swings.update(wanted, contact, advanced=g.row != row, reset=dones.bool())
            err_sum += float(((location - robot.ee_pos_w).norm(dim=-1) * both).sum())
            err_n += float(both.sum())
            centre_sum += float((robot.root_pos_w[:, :2] - centre).norm(dim=1).mean())
            plan_yaw = g.theta0 + g.yaw_rate * g.row_time * g.row.float()
            yaw_err = torch.remainder(yaw_from_quat(robot.root_quat_w) - plan_yaw + torch.pi, 2 * torch.pi) - torch.pi
            yaw_sum += float(yaw_err.abs().mean())
            if t % args.every == 0:
                print(f"steps {t - args.every + 1:4d}-{t:4d}  foot-to-foothold {err_sum / max(err_n, 1):.3f} m  "
                      f"base-to-footholds-centre {centre_sum / args.every:.3f} m  "
                      f"yaw vs plan {yaw_sum / args.every:.3f} rad  plan row {g.row.float().mean():.1f}  "
                      f"Hamming {(missing_sum + extra_sum) / args.every:.3f} (missing {missing_sum / args.every:.3f}, "
                      f"extra {extra_sum / args.every:.3f})")
                err_sum = err_n = centre_sum = yaw_sum = missing_sum = extra_sum = 0.0
    dev, share = profile.result()
    print("deviation by step of the contact command (step: Hamming, share of steps):")
    print("  " + "  ".join(f"{k}{'+' if k == profile.max_step else ''}: {float(dev[k]):.2f} ({float(share[k]):.0%})"
                           for k in range(profile.max_step + 1) if profile.count[k] > 0))
    sw = swings.result()
    print(f"swing commands (per foot, {sw['swing_commands']}): touched down from step {args.settle} on "
          f"{sw['touched']:.1%}, tapped (down, then up again before the switch) {sw['tapped']:.1%}, "
          f"down at the switch {sw['down_at_switch']:.1%}, still down at step 0 {sw['late_lift']:.1%}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
