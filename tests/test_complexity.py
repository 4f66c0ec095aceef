"""No function outside the compiled core and the numpy reference is hard to read: radon grades
each C or better (cyclomatic complexity at most 20, boolean operators and comprehensions
counted), and none is longer than 80 lines.

The core's episode loop and its pure-numpy twin in ``reference.py`` are one long case analysis
each, kept whole so that the two can be read side by side.
"""

import ast
from pathlib import Path

import pytest
from radon.complexity import cc_rank, cc_visit

import rbfnav

PACKAGE = Path(rbfnav.__file__).parent
#: Most cyclomatic complexity allowed (radon's grade C ends at 20).
MOST_COMPLEX = 20
#: Most lines a function may take, its decorators and docstring included.
MOST_LINES = 80


def _modules() -> list[Path]:
    return sorted(
        p
        for p in PACKAGE.rglob("*.py")
        if "core" not in p.relative_to(PACKAGE).parts and p.name != "reference.py"
    )


def _blocks(code: str):
    """Every function and method radon grades, with their closures."""
    todo = list(cc_visit(code))
    while todo:
        block = todo.pop()
        todo += getattr(block, "methods", []) + getattr(block, "closures", [])
        if not hasattr(block, "methods"):
            yield block


def _too_complex(path: Path) -> list[str]:
    return [
        f"{b.name} (line {b.lineno}): {cc_rank(b.complexity)} {b.complexity}"
        for b in _blocks(path.read_text())
        if b.complexity > MOST_COMPLEX
    ]


def _too_long(path: Path) -> list[str]:
    out = []
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef):
            first = min([node.lineno, *(d.lineno for d in node.decorator_list)])
            if (n := node.end_lineno - first + 1) > MOST_LINES:
                out.append(f"{node.name} (line {node.lineno}): {n} lines")
    return out


@pytest.mark.parametrize("path", _modules(), ids=lambda p: str(p.relative_to(PACKAGE)))
def test_every_function_grades_c_or_better_and_fits_80_lines(path):
    assert _too_complex(path) == [] and _too_long(path) == []


def test_the_checks_see_a_complex_and_a_long_function(tmp_path):
    branches = "\n".join(f"    if x == {k}:\n        return {k}" for k in range(21))
    long = "def long(x):\n" + "    x += 1\n" * 80 + "    return x\n"
    bad = tmp_path / "bad.py"
    bad.write_text(f"def tangled(x):\n{branches}\n    return x\n\n\n{long}")
    assert _too_complex(bad) == ["tangled (line 1): D 22"]
    assert _too_long(bad) == ["long (line 47): 82 lines"]
