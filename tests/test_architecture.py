"""The seam holds: only the Simulation and its compiled core touch numba or the kernels."""

import ast
from pathlib import Path

import pytest

import rbfnav

PACKAGE = Path(rbfnav.__file__).parent
SEAM = {"sim.py"}


def _modules() -> list[Path]:
    return sorted(p for p in PACKAGE.rglob("*.py") if "core" not in p.relative_to(PACKAGE).parts)


def _imports(path: Path) -> set[str]:
    """Every module ``path`` imports, resolved to absolute names."""
    rel = path.relative_to(PACKAGE.parent).with_suffix("")
    package = list(rel.parts[:-1])
    names = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            names.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom):
            base = package[: len(package) - node.level + 1] if node.level else []
            mod = ".".join([*base, *(node.module.split(".") if node.module else [])])
            names.add(mod)
            names.update(f"{mod}.{a.name}" for a in node.names)
    return names


def _forbidden(name: str) -> bool:
    return (
        name == "numba"
        or name.startswith("numba.")
        or name == "rbfnav.core"
        or name.startswith("rbfnav.core.")
    )


@pytest.mark.parametrize("path", _modules(), ids=lambda p: str(p.relative_to(PACKAGE)))
def test_no_module_outside_the_seam_imports_numba_or_the_core(path):
    if path.name in SEAM and path.parent == PACKAGE:
        assert any(_forbidden(n) for n in _imports(path))  # the seam does reach the core
        return
    bad = sorted(n for n in _imports(path) if _forbidden(n))
    assert not bad, f"{path.relative_to(PACKAGE)} imports {bad}"


def test_the_check_itself_sees_relative_and_absolute_imports():
    assert _forbidden("rbfnav.core.loop") and _forbidden("numba") and not _forbidden("rbfnav.sim")
    assert "rbfnav.core.value" in _imports(PACKAGE / "sim.py")


def test_numba_appears_only_in_the_core():
    users = [
        p for p in PACKAGE.rglob("*.py") if any(n.split(".")[0] == "numba" for n in _imports(p))
    ]
    assert users and all("core" in p.relative_to(PACKAGE).parts for p in users)
