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
    import subprocess
    import sys

    check = f"{code}; import sys; print(sorted(m for m in sys.modules if m == 'numba'))"
    out = subprocess.run([sys.executable, "-c", check], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


def test_every_public_name_imports():
    import subprocess
    import sys

    code = "import rbfnav; print(all(getattr(rbfnav, n) is not None for n in rbfnav.__all__))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "True"
    assert set(rbfnav.__all__) <= set(dir(rbfnav))
    with pytest.raises(AttributeError, match="no attribute 'nothing'"):
        rbfnav.nothing  # noqa: B018
