"""rbfnav: reinforcement learning of mobile-robot navigation with a probabilistic RBF value function.

An implementation of M. Pluciński, "Some improvements in the reinforcement
learning of a mobile robot": a normalised RBF network V(x) learned by TD
(equation 6) while the robot steers greedily, with the paper's three
improvements (negative reinforcement, heuristic bypass, gradual learning).
"""

__version__ = "0.1.0"

from .agent import PRBFAgent
from .config import Config, load_config
from .envs import NavigationEnv, register
from .errors import ConfigError, MapError, ModelError, RbfnavError
from .evaluation import Evaluation, evaluate
from .learner import Episode, TDLearner
from .maps import builtin_names, load_map
from .model import Model, load_model, save_model
from .prbf import PRBF
from .trainer import Trainer
from .world import Circle, OccupancyGrid, Polygon, Rectangle, World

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
