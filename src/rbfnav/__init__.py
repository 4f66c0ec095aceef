"""rbfnav: reinforcement learning of mobile-robot navigation with a probabilistic RBF value function.

An implementation of M. Pluciński, "Some improvements in the reinforcement
learning of a mobile robot": a normalised RBF network V(x) learned by TD
(equation 6) while the robot steers greedily, with the paper's three
improvements (negative reinforcement, heuristic bypass, gradual learning).
"""

__version__ = "0.1.0"

from importlib import import_module
from typing import TYPE_CHECKING

from .config import Config, load_config
from .errors import ConfigError, MapError, ModelError, RbfnavError
from .maps import builtin_names, load_map
from .maps.world import Circle, OccupancyGrid, Polygon, Rectangle, World
from .policy.envs import register

#: The public names whose modules use the compiled core, and those modules: imported when a name
#: is first asked for, so that ``import rbfnav`` (and ``import rbfnav.maps``) does not load numba.
_LAZY = {
    "PRBFAgent": "policy.agent",
    "NavigationEnv": "policy.envs",
    "Evaluation": "policy.evaluation",
    "evaluate": "policy.evaluation",
    "Episode": "learning.learner",
    "TDLearner": "learning.learner",
    "Model": "learning.model",
    "load_model": "learning.model",
    "save_model": "learning.model",
    "PRBF": "learning.prbf",
    "Trainer": "learning.trainer",
}

if TYPE_CHECKING:
    from .learning.learner import Episode, TDLearner
    from .learning.model import Model, load_model, save_model
    from .learning.prbf import PRBF
    from .learning.trainer import Trainer
    from .policy.agent import PRBFAgent
    from .policy.envs import NavigationEnv
    from .policy.evaluation import Evaluation, evaluate


def __getattr__(name: str):
    """The public names of :data:`_LAZY`, from their modules on first use."""
    if name in _LAZY:
        value = getattr(import_module(f".{_LAZY[name]}", __name__), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted({*globals(), *_LAZY})


register()

__all__ = [
    "PRBF",
    "Circle",
    "Config",
    "ConfigError",
    "Episode",
    "Evaluation",
    "MapError",
    "Model",
    "ModelError",
    "NavigationEnv",
    "OccupancyGrid",
    "PRBFAgent",
    "Polygon",
    "RbfnavError",
    "Rectangle",
    "TDLearner",
    "Trainer",
    "World",
    "builtin_names",
    "evaluate",
    "load_config",
    "load_map",
    "load_model",
    "save_model",
]
