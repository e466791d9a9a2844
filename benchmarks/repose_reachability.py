"""Are the repose targets a policy stops short of the ones its arms cannot reach?

Rolls a Humanoid-Bimanual policy out on repose only (noise-free, the ranges as configured, play.py's
evaluator and its measured steps) and records every target an env was given: the measured steps
spent on it, the pose errors there, and whether it was reached. Then, for each target, IK from the
default pose (plain MuJoCo, as benchmarks/bimanual_reach.py) for both hands to their repose contact
points on the box at that pose, and the targets, their steps, errors and goals split by how far the
worse hand's IK ends from its point. A target the arms cannot reach costs pose error whatever the
policy does; targets stay until they are reached, so such a target keeps its env for the rest of the
episode. Then the same split by each of the target's six components from the box's rest pose (its
offset along world x / y / z and its rotation vector about the rest frame's x / y / z, by size, in
thirds of the targets), apart for the episodes' first targets, which start from the box on the
table, and the later ones, and only over the targets whose end was seen (reached, or held to the
end of an episode), since one still held when the rollout stops may yet be reached: which
targets, not only which reach, hold a policy back.

    python benchmarks/repose_reachability.py --checkpoint CKPT --num_envs 64 --steps 1050 \\
        cfg/recipes/g1_damped_arms.yaml cfg/recipes/palm_friction.yaml
"""

from __future__ import annotations

import numpy as np
import torch

from bimanual_rollout import load_rollout, parse_rollout_args, rollout_parser

#: Upper edges (m) of the IK classes: the worse hand within 1 cm, within 3 cm, and the rest.
IK_EDGES = (0.01, 0.03)


class TargetLog:
    """Each target an env held, as an :func:`~contact_explicit.rl.evaluate.evaluate` callback: its
    pose, the measured steps under it, their summed position and rotation errors, and whether it
    was reached (an env's last targets, still held when the rollout ends, count as not reached)."""

    def __init__(self, env, term_name: str):
        self.env, self.term = env, env.command_manager.terms[term_name]
        n, dev = env.num_envs, env.device
        # The targets held, (num_envs, 3) and (num_envs, 4), from the first step on (evaluate()
        # resets the env, drawing new ones, after this is made).
        self.pos: torch.Tensor | None = None
        self.quat: torch.Tensor | None = None
        self.sums = torch.zeros(n, 3, dtype=torch.float64, device=dev)          # steps, pos, rot error
        self.first = torch.ones(n, dtype=torch.bool, device=dev)                # held target is its episode's first
        self.closed: list[tuple[torch.Tensor, ...]] = []

    def _close(self, mask: torch.Tensor, reached: torch.Tensor, started: torch.Tensor) -> None:
        self.closed.append((self.pos[mask].cpu(), self.quat[mask].cpu(), self.sums[mask].cpu(), reached[mask].cpu(),
                            self.first[mask].cpu()))
        self.sums[mask] = 0.0
        self.pos[mask], self.quat[mask] = self.term.target_pos[mask], self.term.target_quat[mask]
        self.first[mask] = started[mask]

    def __call__(self, step: int, evaluator) -> None:
        env, term = self.env, self.term
        if self.pos is None:
            self.pos, self.quat = term.target_pos.clone(), term.target_quat.clone()
        started = env.episode_length_buf == 0
        reached = (term.goal_reached > 0) & ~started
        changed = started | reached
        if changed.any():
            self._close(changed, reached, started)
        if step <= evaluator.warmup_steps:
            return
        valid = (env.episode_length_buf >= evaluator.min_episode_steps).to(torch.float64)
        self.sums += torch.stack([valid, term.pos_error.double() * valid, term.rot_error.double() * valid], dim=1)

    def targets(self) -> tuple[torch.Tensor, ...]:
        """Every target, the open ones closed as not reached: positions (T, 3), orientations (T, 4),
        sums (T, 3: measured steps, position and rotation error), reached (T,), whether it was its
        episode's first (T,) and whether it was still held when the rollout ended (T,)."""
        n = self.env.num_envs
        closed = [(*c, torch.zeros(len(c[0]), dtype=torch.bool)) for c in self.closed]
        closed.append((self.pos.cpu(), self.quat.cpu(), self.sums.cpu(), torch.zeros(n, dtype=torch.bool),
                       self.first.cpu(), torch.ones(n, dtype=torch.bool)))
        return tuple(torch.cat(parts) for parts in zip(*closed))


def split_targets(values: np.ndarray, sums: np.ndarray, reached: np.ndarray, edges: tuple[float, ...],
                  name: str) -> list[dict]:
    """Targets in classes of a per-target value >= 0 (``values`` (T,), e.g. the worse hand's IK
    error in m) at ``edges``, each class named by ``{name}_from`` and ``{name}_to``: per class its
    share of the targets and of the measured steps (``sums`` (T, 3): steps, summed position and
    rotation errors), its step-mean errors and the share of its targets reached (``reached`` (T,))."""
    bounds = (0.0, *edges, np.inf)
    cls = np.digitize(values, edges)                   # 0: below edges[0], ...
    total_steps = max(sums[:, 0].sum(), 1.0)
    rows = []
    for c in range(len(bounds) - 1):
        m = cls == c
        steps = sums[m, 0].sum()
        rows.append({f"{name}_from": bounds[c], f"{name}_to": bounds[c + 1], "targets": int(m.sum()),
                     "target_share": float(m.mean()) if len(m) else 0.0, "step_share": float(steps / total_steps),
                     "pos_error": float(sums[m, 1].sum() / steps) if steps else None,
                     "rot_error": float(sums[m, 2].sum() / steps) if steps else None,
                     "reached_share": float(reached[m].mean()) if m.any() else None})
    return rows


#: The target components of :func:`split_by_component`, in its columns' order.
COMPONENTS = ("offset_x", "offset_y", "offset_z", "rotvec_x", "rotvec_y", "rotvec_z")


def split_by_component(components: np.ndarray, sums: np.ndarray, reached: np.ndarray) -> dict[str, list[dict]]:
    """:func:`split_targets` on each column's size of ``components`` (T, 6; :data:`COMPONENTS`), in
    thirds of the targets (edges at the sizes' terciles)."""
    out = {}
    for i, key in enumerate(COMPONENTS):
        size = np.abs(components[:, i])
        out[key] = split_targets(size, sums, reached, tuple(np.quantile(size, [1 / 3, 2 / 3]).tolist()), "size")
    return out


def main(argv: list[str] | None = None) -> int:
    p = rollout_parser(__doc__, num_envs=64, steps=1050)
    args = parse_rollout_args(p, argv)

    from bimanual_reach import worse_hand_ik_error

    from contact_explicit.rl.evaluate import evaluate
    from contact_explicit.utils.io import write_json
    from contact_explicit.utils.math import quat_conjugate, quat_mul, quat_to_rotvec

    loaded = load_rollout(args, "repose")
    if loaded is None:
        return 2
    env, policy = loaded
    env.reset()
    start_qpos = env.sim.qpos[0].cpu().numpy().copy()   # the default pose (a copy: qpos is stepped)
    log = TargetLog(env, "object_pose")
    metrics = evaluate(env, policy, args.steps, warmup_steps=args.warmup_steps, callback=log)
    pos, quat, sums, reached, first, held = log.targets()
    measured = sums[:, 0] > 0                            # targets under which a step was measured
    pos, quat, sums, reached, first, held = (pos[measured], quat[measured], sums[measured].numpy(),
                                             reached[measured].numpy(), first[measured].numpy(), held[measured].numpy())
    obj = env.objects["object"]
    rest_inv = quat_conjugate(obj.default_quat.cpu()).expand(len(quat), 4)
    components = torch.cat([pos - obj.default_pos.cpu(), quat_to_rotvec(quat_mul(rest_inv, quat))], dim=1).numpy()
    groups = {"first": first & ~held, "later": ~first & ~held}          # targets whose end was seen
    by_component = {g: split_by_component(components[m], sums[m], reached[m]) for g, m in groups.items() if m.any()}
    ik = worse_hand_ik_error(env, env.command_manager.terms["object_pose"], "arms", start_qpos, pos, quat)
    rows = split_targets(ik, sums, reached, IK_EDGES, "ik")
    print(f"{len(ik)} targets with measured steps; by the worse hand's IK error from the default pose:")
    print("  IK error (m)   targets  share  steps  pos (m)  rot (rad)  reached")
    fmt = lambda v, f: "-" if v is None else format(v, f)   # noqa: E731
    for r in rows:
        print(f"  {r['ik_from']:.2f}-{r['ik_to']:<6.2f}  {r['targets']:7d}  {r['target_share']:5.2f}  {r['step_share']:5.2f}"
              f"  {fmt(r['pos_error'], '7.3f')}  {fmt(r['rot_error'], '9.3f')}  {fmt(r['reached_share'], '7.2f')}")
    for group, split in by_component.items():
        print(f"{group} targets whose end was seen ({int(groups[group].sum())}), in thirds by the size of each "
              f"component from rest (offsets in m along world x / y / z, rotation vector in rad about the rest "
              f"frame's axes): reached; pos (m); rot (rad)")
        for key, classes in split.items():
            print(f"  {key:8s}  " + "  |  ".join(
                f"{r['size_from']:.2f}-{min(r['size_to'], 9.99):.2f}: {fmt(r['reached_share'], '.2f')}; "
                f"{fmt(r['pos_error'], '.3f')}; {fmt(r['rot_error'], '.3f')}" for r in classes))
    print(f"all measured steps: {metrics['object_pos_error']:.4f} m, {metrics['object_rot_error']:.4f} rad")
    if args.json:
        write_json(args.json, {"checkpoint": str(args.checkpoint), "num_envs": args.num_envs, "steps": args.steps,
                               "overrides": args.overrides, "object_pos_error": metrics["object_pos_error"],
                               "object_rot_error": metrics["object_rot_error"], "by_ik_error": rows,
                               "by_target_component": by_component,
                               "ik_error_quantiles": dict(zip(("q10", "q50", "q90"),
                                                              np.quantile(ik, [0.1, 0.5, 0.9]).tolist()))})
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
