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
from .envs import register
from .errors import ConfigError, MapError, ModelError, RbfnavError
from .maps import builtin_names, load_map
from .world import Circle, OccupancyGrid, Polygon, Rectangle, World

#: The public names whose modules use the compiled core, and those modules: imported when a name
#: is first asked for, so that ``import rbfnav`` (and ``import rbfnav.maps``) does not load numba.
_LAZY = {
    "PRBFAgent": "agent",
    "NavigationEnv": "envs",
    "Evaluation": "evaluation",
    "evaluate": "evaluation",
    "Episode": "learner",
    "TDLearner": "learner",
    "Model": "model",
    "load_model": "model",
    "save_model": "model",
    "PRBF": "prbf",
    "Trainer": "trainer",
}

if TYPE_CHECKING:
    from .agent import PRBFAgent
    from .envs import NavigationEnv
    from .evaluation import Evaluation, evaluate
    from .learner import Episode, TDLearner
    from .model import Model, load_model, save_model
    from .prbf import PRBF
    from .trainer import Trainer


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
