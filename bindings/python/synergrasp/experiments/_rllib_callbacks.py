"""The RLlib callback of ``python -m synergrasp.experiments.rllib``: finished episodes, per runner.

A module of its own because it imports Ray at the top (the class subclasses RLlib's callback);
the env runners unpickle it by its name, so every node needs the ``synergrasp`` package.
"""

from __future__ import annotations

from typing import Any

from ray.rllib.callbacks.callbacks import RLlibCallback

#: The key under which each env runner reports its finished episodes to the driver.
EPISODES_KEY = "synergrasp_episodes"


class EpisodeLog(RLlibCallback):
    """Reports each finished episode as ``(runner, return, length, is_success)``.

    ``runner`` is the env runner's ``worker_index`` (1 .. num_env_runners; 0: the driver's own);
    the rows of all runners arrive in the iteration's ``result["env_runners"][EPISODES_KEY]``
    (an ``item_series``: cleared after each iteration).
    """

    def on_episode_end(self, *, episode: Any, env_runner: Any = None, metrics_logger: Any = None, **kwargs: Any) -> None:
        info = episode.get_infos(-1)
        row = (int(env_runner.worker_index or 0), float(episode.get_return()), int(len(episode)), bool(info.get("is_success", False)))
        metrics_logger.log_value(EPISODES_KEY, row, reduce="item_series")
