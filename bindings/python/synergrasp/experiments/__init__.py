"""Experiments built on :mod:`synergrasp.train`.

- :mod:`synergrasp.experiments.ablate`: ``python -m synergrasp.experiments.ablate``, the RL
  ablation over the action spaces (raw forces, static synergies k in {2, 4, 8}, dynamic
  synergies): PPO with the same budget and seeds in each, learning curves with confidence bands,
  and a summary table that ``synergrasp reproduce`` merges into its report (``results/rl``).
- :mod:`synergrasp.experiments.rllib`: ``python -m synergrasp.experiments.rllib``, PPO on Ray
  RLlib's env runners (a local Ray instance or a cluster), checkpoints, and the actor exported
  for ``synergrasp rollout --policy mlp:FILE`` (``docs/rllib.md``).
"""

__all__ = ["ablate", "rllib"]
