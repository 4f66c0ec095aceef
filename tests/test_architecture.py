"""The layers hold: a module imports only from its own layer and the layers below it, and only the
Simulation and its compiled core touch numba or the kernels.

:data:`LAYERS` is the order of docs/architecture.md, bottom first. Every import counts, at the
top of a module or inside a function (a lazy import still runs, later), but not one under
``if TYPE_CHECKING:``, which never runs.
"""

import ast
import subprocess
import sys
from pathlib import Path

import pytest

import rbfnav

PACKAGE = Path(rbfnav.__file__).parent

#: The layers, bottom first, and the modules or folders (relative to the package) in each.
LAYERS: list[tuple[str, tuple[str, ...]]] = [
    ("base", ("errors", "files", "progress", "interrupts")),
    ("config", ("config",)),
    ("core", ("core",)),
    ("seam", ("sim", "kernels", "robot")),
    ("maps", ("maps",)),
    ("learning", ("learning",)),
    ("viz", ("viz",)),
    ("policy", ("policy",)),
    ("planners", ("planners",)),
    ("experiments", ("experiments",)),
    ("interface", ("cli", "bench", "reference", "__main__", "__init__")),
]
#: The modules outside the core that may import it: the Simulation, and the numeric helpers the
#: value function and the map take from the core (which import neither, so that no circle runs
#: through the Simulation).
SEAM = ("rbfnav.sim", "rbfnav.kernels")


def _modules() -> list[Path]:
    return sorted(PACKAGE.rglob("*.py"))


def _name(path: Path) -> str:
    rel = path.relative_to(PACKAGE.parent).with_suffix("")
    parts = list(rel.parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _layer(module: str) -> int | None:
    """The index in :data:`LAYERS` of an ``rbfnav`` module (None: not placed in any layer)."""
    parts = module.split(".")[1:] or ["__init__"]
    for k, (_, members) in enumerate(LAYERS):
        if parts[0] in members:
            return k
    return None


def _type_checking(node: ast.AST) -> bool:
    """Whether ``node`` is ``if TYPE_CHECKING:`` (or ``typing.TYPE_CHECKING``): its body never runs."""
    return isinstance(node, ast.If) and ast.unparse(node.test) in (
        "TYPE_CHECKING",
        "typing.TYPE_CHECKING",
    )


def _imports(path: Path, module: str | None = None, *, types: bool = False) -> set[str]:
    """Every module (or name in one) that ``path`` imports at run time (``types``: and under
    ``if TYPE_CHECKING:``), as absolute names; ``module``: the name it is read as (default:
    its own)."""
    module = module or _name(path)
    package = module.split(".") if path.name == "__init__.py" else module.split(".")[:-1]
    names: set[str] = set()

    def visit(node: ast.AST) -> None:
        for child in ast.iter_child_nodes(node):
            if _type_checking(child) and not types:
                for other in child.orelse:  # the else branch does run
                    visit(ast.Module(body=[other], type_ignores=[]))
                continue
            if isinstance(child, ast.Import):
                names.update(a.name for a in child.names)
            elif isinstance(child, ast.ImportFrom):
                base = package[: len(package) - child.level + 1] if child.level else []
                mod = ".".join([*base, *(child.module.split(".") if child.module else [])])
                names.add(mod)
                names.update(f"{mod}.{a.name}" for a in child.names)
            visit(child)

    visit(ast.parse(path.read_text()))
    return names


def _targets(path: Path, module: str | None = None, *, types: bool = False) -> set[str]:
    """The ``rbfnav`` modules ``path`` imports (a name imported from a module counts as that
    module; a public name taken from the package root counts as the module that defines it; the
    root itself, every module's parent, is always loaded first and does not count)."""
    out = set()
    for n in _imports(path, module, types=types):
        if not n.startswith("rbfnav."):
            continue
        parts = n.split(".")
        if len(parts) == 2 and not _exists(parts):  # `from .. import TDLearner`
            home = getattr(getattr(rbfnav, parts[1], None), "__module__", None)
            if home is not None and home.startswith("rbfnav."):
                out.add(home)
            continue
        # `from .learning import prbf` names a module; `from .errors import MapError` a name
        while len(parts) > 2 and not _exists(parts):
            parts = parts[:-1]
        out.add(".".join(parts))
    return out


def _exists(parts: list[str]) -> bool:
    where = PACKAGE.parent.joinpath(*parts)
    return where.with_suffix(".py").is_file() or (where / "__init__.py").is_file()


def _upward(path: Path, module: str | None = None) -> list[str]:
    """The imports of ``path`` (read as ``module``) that reach a higher layer than its own."""
    own = _layer(module or _name(path))
    return sorted(
        f"{t} ({LAYERS[_layer(t)][0]})"
        for t in _targets(path, module)
        if _layer(t) is not None and _layer(t) > own
    )


def _forbidden(name: str) -> bool:
    return name.split(".")[0] == "numba" or name == "rbfnav.core" or name.startswith("rbfnav.core.")


@pytest.mark.parametrize("path", _modules(), ids=lambda p: str(p.relative_to(PACKAGE)))
def test_every_module_is_in_a_layer_and_imports_no_higher_one(path):
    assert _layer(_name(path)) is not None, f"{_name(path)} is in no layer of LAYERS"
    if path.name == "__init__.py" and path.parent == PACKAGE:
        return  # the public names: the top, which may import every layer
    assert _upward(path) == [], f"{_name(path)} ({LAYERS[_layer(_name(path))][0]}) imports up"


@pytest.mark.parametrize("path", _modules(), ids=lambda p: str(p.relative_to(PACKAGE)))
def test_no_module_outside_the_seam_imports_numba_or_the_core(path):
    name = _name(path)
    if name in SEAM:
        assert any(_forbidden(n) for n in _imports(path))  # the seam does reach the core
        return
    if name.startswith("rbfnav.core"):
        return
    bad = sorted(n for n in _imports(path) if _forbidden(n))
    assert not bad, f"{name} imports {bad}"


def test_the_checks_see_what_they_should(tmp_path):
    assert _forbidden("rbfnav.core.loop") and _forbidden("numba") and not _forbidden("rbfnav.sim")
    assert "rbfnav.core.value" in _imports(PACKAGE / "sim.py")
    assert _layer("rbfnav.sim") < _layer("rbfnav.maps.world") < _layer("rbfnav.learning.prbf")
    assert _layer("rbfnav.nowhere") is None
    # a mutant, read as a module of maps/: it imports the learner and numba inside a function,
    # and the environments only for type checking
    fake = tmp_path / "mutant.py"
    fake.write_text(
        "from typing import TYPE_CHECKING\n"
        "if TYPE_CHECKING:\n    from ..policy.envs import NavigationEnv\n"
        "else:\n    from ..viz import plotting\n"
        "def f():\n    import numba\n    from ..learning import learner\n"
        "    from .. import PRBFAgent\n    return learner\n"
    )
    name = "rbfnav.maps.mutant"
    assert "rbfnav.learning.learner (learning)" in _upward(fake, name)
    assert "rbfnav.viz.plotting (viz)" in _upward(fake, name)  # the else branch runs
    assert "rbfnav.policy.agent (policy)" in _upward(fake, name)  # a public name of the root
    assert "numba" in _imports(fake, name)
    assert "rbfnav.policy.envs" not in _targets(fake, name)


def test_numba_appears_only_in_the_core():
    users = [
        p for p in PACKAGE.rglob("*.py") if any(n.split(".")[0] == "numba" for n in _imports(p))
    ]
    assert users and all("core" in p.relative_to(PACKAGE).parts for p in users)


@pytest.mark.parametrize(
    "code",
    [
        "import rbfnav",
        "import rbfnav.maps",
        "import rbfnav; rbfnav.load_map('paper-fig5'); rbfnav.Config(); rbfnav.builtin_names()",
        "import gymnasium, rbfnav; gymnasium.spec('rbfnav/Navigation-v0')",
    ],
)
def test_importing_the_package_or_a_map_does_not_load_the_compiled_core(code):
    check = f"{code}; import sys; print(sorted(m for m in sys.modules if m == 'numba'))"
    out = subprocess.run([sys.executable, "-c", check], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


def test_every_public_name_imports():
    code = "import rbfnav; print(all(getattr(rbfnav, n) is not None for n in rbfnav.__all__))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "True"
    assert set(rbfnav.__all__) <= set(dir(rbfnav))
    with pytest.raises(AttributeError, match="no attribute 'nothing'"):
        rbfnav.nothing  # noqa: B018


def _circles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The import circles of ``graph`` (module -> the modules it imports): its strongly
    connected components of more than one module, or of one that imports itself (Tarjan)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on: set[str] = set()
    out: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in sorted(graph.get(v, ())):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            part = []
            while True:
                w = stack.pop()
                on.discard(w)
                part.append(w)
                if w == v:
                    break
            if len(part) > 1 or v in graph.get(v, ()):
                out.append(sorted(part))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return out


def _package_graph() -> dict[str, set[str]]:
    """Every module of the package and the package modules it imports, at run time or for types
    (the package root, which imports every layer's public names, left out)."""
    graph = {}
    for path in _modules():
        name = _name(path)
        if name == "rbfnav":
            continue
        graph[name] = {t for t in _targets(path, types=True) if t != "rbfnav" and t != name}
    return graph


def test_no_module_imports_one_that_imports_it_back():
    assert _circles(_package_graph()) == []


def test_the_circle_check_finds_a_circle_of_types_only(tmp_path):
    assert _circles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]
    assert _circles({"a": {"b"}, "b": set()}) == []
    fake = tmp_path / "mutant.py"
    fake.write_text(
        "from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n    from .world import World\n"
    )
    assert "rbfnav.maps.world" in _targets(fake, "rbfnav.maps.mutant", types=True)
    assert "rbfnav.maps.world" not in _targets(fake, "rbfnav.maps.mutant")
