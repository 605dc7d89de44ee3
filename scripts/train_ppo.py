"""Train a PPO searcher on the environment for a fixed budget of steps, then compare it with FFS
and a random policy on held-out starts (cost indicator, success), whatever that shows.

Needs the optional extra ``rl`` (Stable-Baselines3 and PyTorch; not part of the tests):

    pip install -e '.[rl]'
    python scripts/train_ppo.py [--world steinman6] [--source B] [--steps 20000] [--envs 2]
                                [--held-out 10] [--travel-factor 10] [--seed 0] [--out out/train_ppo]

Training episodes are trials (seed + i, trial k) of the environment's i-th worker; the held-out
starts are trial 0 of seeds 100000, 100001, ..., which training never draws. All three policies
run the same held-out trials under the same settings (a paired comparison). Writes model.zip,
vecnormalize.pkl, eval.jsonl (one line per trial), summary.json and eval.png into ``--out``.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

HELD_OUT_SEED = 100_000


def make_settings(travel_factor: float):
    from ffs_bullet.experiments.trial import Budget, TrialSettings

    return TrialSettings(budget=Budget(travel_factor=travel_factor))


def train(args, settings):
    import gymnasium as gym
    from stable_baselines3 import PPO
    from stable_baselines3.common.callbacks import BaseCallback
    from stable_baselines3.common.env_util import make_vec_env
    from stable_baselines3.common.vec_env import SubprocVecEnv, VecNormalize
    from tqdm import tqdm

    from ffs_bullet.envs import ENV_ID

    def make():
        import ffs_bullet.envs  # noqa: F401  (registers the environment in the worker)

        return gym.wrappers.RescaleAction(gym.make(ENV_ID, world=args.world, source=args.source, settings=settings),
                                          -1.0, 1.0)

    venv = VecNormalize(make_vec_env(make, n_envs=args.envs, seed=args.seed, vec_env_cls=SubprocVecEnv),
                        norm_obs=True, norm_reward=False)
    n_steps = max(64, 512 // args.envs)
    model = PPO("MultiInputPolicy", venv, n_steps=n_steps, batch_size=128, seed=args.seed, verbose=0, device="cpu")
    rollout = n_steps * args.envs  # PPO learns in whole rollouts: the budget rounds up to one

    class Progress(BaseCallback):
        def _on_training_start(self):
            self.bar = tqdm(total=-(-args.steps // rollout) * rollout, desc="PPO steps", unit="step")

        def _on_step(self):
            self.bar.update(self.training_env.num_envs)
            return True

        def _on_training_end(self):
            self.bar.close()

    t0 = time.perf_counter()
    model.learn(total_timesteps=args.steps, callback=Progress())
    seconds = time.perf_counter() - t0
    out = Path(args.out)
    model.save(out / "model.zip")
    venv.save(str(out / "vecnormalize.pkl"))
    venv.close()
    return model, str(out / "vecnormalize.pkl"), seconds, int(model.num_timesteps)


def evaluate(args, settings, model, norm_path) -> list[dict]:
    """Every policy on every held-out start; one row per trial."""
    import gymnasium as gym
    from stable_baselines3.common.vec_env import DummyVecEnv, VecNormalize
    from tqdm import tqdm

    from ffs_bullet.envs import RadioSearchEnv, controller_policy

    env = RadioSearchEnv(world=args.world, source=args.source, settings=settings)
    scaled = gym.wrappers.RescaleAction(env, -1.0, 1.0)
    norm = VecNormalize.load(norm_path, DummyVecEnv([lambda: scaled]))
    norm.training = False
    rows = []
    seeds = [HELD_OUT_SEED + k for k in range(args.held_out)]
    for name in ("ppo", "ffs", "random"):
        for seed in tqdm(seeds, desc=f"held out: {name}", unit="trial"):
            obs, info = env.reset(seed=seed)
            env.action_space.seed(seed)
            policy = controller_policy("ffs", env) if name == "ffs" else None
            done = False
            while not done:
                if name == "ppo":
                    batch = norm.normalize_obs({k: v[None] for k, v in obs.items()})
                    action, _ = model.predict(batch, deterministic=True)
                    obs, _, term, trunc, info = scaled.step(action[0])
                else:
                    action = policy(obs, info) if policy else env.action_space.sample()
                    obs, _, term, trunc, info = env.step(action)
                done = term or trunc
            r = info["result"]
            rows.append({"policy": name, "seed": seed, "success": r["success"], "reason": r["reason"],
                         "cost_indicator": r["cost_indicator"], "path_length_m": r["path_length_m"],
                         "steps": r["steps"]})
    env.close()
    return rows


def summarise(rows: list[dict]) -> dict:
    out = {}
    for name in dict.fromkeys(r["policy"] for r in rows):
        mine = [r for r in rows if r["policy"] == name]
        ci = np.array([r["cost_indicator"] for r in mine])
        out[name] = {"trials": len(mine), "success_rate": float(np.mean([r["success"] for r in mine])),
                     "cost_indicator_median": float(np.median(ci)),
                     "share_1_5": float(np.mean((ci >= 1) & (ci <= 5))),
                     "reasons": {k: sum(r["reason"] == k for r in mine) for k in sorted({r["reason"] for r in mine})}}
    return out


def figure(rows: list[dict], path: Path, title: str) -> None:
    from ffs_bullet.figures.plots import plt

    names = list(dict.fromkeys(r["policy"] for r in rows))
    fig, ax = plt.subplots(figsize=(6, 3.6))
    for i, name in enumerate(names):
        ci = [r["cost_indicator"] for r in rows if r["policy"] == name]
        ok = [r["success"] for r in rows if r["policy"] == name]
        x = i + np.linspace(-0.15, 0.15, len(ci))
        ax.scatter(x, ci, c=["#1f7f3f" if s else "#c03030" for s in ok], s=18, zorder=3)
        ax.hlines(np.median(ci), i - 0.3, i + 0.3, color="black", zorder=4)
    ax.set_xticks(range(len(names)), names)
    ax.set_yscale("log")
    ax.set_ylabel("cost indicator (log; green: success)")
    ax.set_title(title, fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--world", default="steinman6", help="world name or YAML path (default steinman6)")
    parser.add_argument("--source", default="B", help="source name (default B)")
    parser.add_argument("--steps", type=int, default=20000, help="training budget in environment steps (default 20000)")
    parser.add_argument("--envs", type=int, default=2, help="training environments in worker processes (default 2)")
    parser.add_argument("--held-out", type=int, default=10, help="held-out starts per policy (default 10)")
    parser.add_argument("--travel-factor", type=float, default=10.0,
                        help="travel budget as a multiple of the initial distance, for training and evaluation "
                             "alike (default 10; the command line's trials use 60)")
    parser.add_argument("--seed", type=int, default=0, help="seed of training (default 0)")
    parser.add_argument("--out", default="out/train_ppo", help="output folder (default out/train_ppo)")
    args = parser.parse_args(argv)
    try:
        import stable_baselines3  # noqa: F401
        import torch
    except ModuleNotFoundError as exc:
        print(f"train_ppo: error: {exc.name} is missing: pip install -e '.[rl]'", file=sys.stderr)
        return 2
    from ffs_bullet.errors import InputError

    torch.set_num_threads(1)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    try:
        settings = make_settings(args.travel_factor)
        model, norm_path, seconds, trained = train(args, settings)
        rows = evaluate(args, settings, model, norm_path)
    except InputError as exc:
        print(f"train_ppo: error: {exc}", file=sys.stderr)
        return 2
    (out / "eval.jsonl").write_text("".join(json.dumps(r) + "\n" for r in rows))
    summary = {"world": args.world, "source": args.source, "steps": trained, "envs": args.envs,
               "training_s": seconds, "travel_factor": args.travel_factor, "held_out_seeds":
               [HELD_OUT_SEED, HELD_OUT_SEED + args.held_out - 1], "policies": summarise(rows)}
    (out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    figure(rows, out / "eval.png", f"{args.world} source {args.source}: PPO after {trained} steps, FFS, random; "
                                   f"{args.held_out} held-out starts")
    print(f"PPO trained for {trained} steps in {seconds:.0f} s; held-out starts: {args.held_out}")
    print(f"{'policy':>8} {'success':>8} {'median CI':>10} {'CI in [1,5]':>12}  reasons")
    for name, s in summary["policies"].items():
        print(f"{name:>8} {s['success_rate']:>8.0%} {s['cost_indicator_median']:>10.2f} {s['share_1_5']:>12.0%}  "
              f"{s['reasons']}")
    print(f"files in {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
