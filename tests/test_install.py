"""The installation the README gives: the CPU build of torch, and CI running the README's command.

PyPI's torch wheels for Linux x86-64 are CUDA builds (they pull the nvidia-* packages, gigabytes);
the CPU build, ``torch==2.13.0+cpu``, lies on PyTorch's own index. pyproject.toml pins the CPU
build there, so that a bare install cannot pull CUDA (it fails, naming the pin, on a machine whose
pip sees only PyPI), and the README's test command installs torch from that index first. These
tests resolve the pins and the README's command with pip itself, against a local index that holds
both builds as PyPI and PyTorch's index together would (the network is not used).
"""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
import tomllib
import zipfile
from pathlib import Path

import pytest
from packaging.requirements import Requirement

ROOT = Path(__file__).resolve().parents[1]
PYTORCH_CPU_INDEX = "https://download.pytorch.org/whl/cpu"
LINUX_X86 = {"sys_platform": "linux", "platform_machine": "x86_64"}


def _quick_start() -> list[str]:
    """The README's two Quick start commands."""
    text = (ROOT / "README.md").read_text()
    block = text.split("## Quick start", 1)[1].split("```sh", 1)[1].split("```", 1)[0]
    return [line for line in block.strip().splitlines() if line.strip()]


def _torch_pins(extra: str) -> list[Requirement]:
    meta = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    reqs = [Requirement(r) for r in meta["optional-dependencies"][extra]]
    return [r for r in reqs if r.name == "torch"]


def test_ci_runs_the_readmes_test_command():
    test_command = _quick_start()[1]
    assert "pytest" in test_command
    assert test_command in (ROOT / ".ci" / "run").read_text().splitlines()


@pytest.mark.parametrize("extra", ["peers", "test"])
def test_torch_is_pinned_to_the_cpu_build_on_linux_x86(extra):
    pins = [r for r in _torch_pins(extra) if r.marker is None or r.marker.evaluate(LINUX_X86)]
    assert [str(r.specifier) for r in pins] == ["==2.13.0+cpu"]
    # the plain 2.13.0 (PyPI's CUDA build on this platform) does not satisfy the pin
    assert not pins[0].specifier.contains("2.13.0")
    # elsewhere (macOS, Windows, ARM Linux) the plain release, which is a CPU build there
    mac = {"sys_platform": "darwin", "platform_machine": "arm64"}
    others = [r for r in _torch_pins(extra) if r.marker is not None and r.marker.evaluate(mac)]
    assert [str(r.specifier) for r in others] == ["==2.13.0"]


def _wheel(folder: Path, version: str) -> None:
    """A stand-in torch wheel of ``version``: metadata only, installable anywhere."""
    dist = f"torch-{version}.dist-info"
    with zipfile.ZipFile(folder / f"torch-{version}-py3-none-any.whl", "w") as z:
        z.writestr(f"{dist}/METADATA", f"Metadata-Version: 2.1\nName: torch\nVersion: {version}\n")
        z.writestr(
            f"{dist}/WHEEL",
            "Wheel-Version: 1.0\nGenerator: rbfnav-tests\nRoot-Is-Purelib: true\nTag: py3-none-any\n",
        )
        z.writestr(f"{dist}/RECORD", "")


def _index(root: Path, versions: list[str]) -> str:
    """A PEP 503 simple index at ``root`` holding stand-in torch wheels; its file URL."""
    folder = root / "simple" / "torch"
    folder.mkdir(parents=True)
    links = []
    for v in versions:
        _wheel(folder, v)
        links.append(f'<a href="torch-{v}-py3-none-any.whl">torch-{v}-py3-none-any.whl</a>')
    (folder / "index.html").write_text("<html><body>" + "".join(links) + "</body></html>")
    return (root / "simple").as_uri()


def _pip_resolves(args: list[str]) -> tuple[int, str, str | None]:
    """Run ``pip install --dry-run`` with ``args`` and no configuration of this machine
    (its wheel-house holds the CPU build already); the exit code, stderr and the torch version
    pip chose (None if none)."""
    env = {k: v for k, v in os.environ.items() if not k.startswith("PIP_")}
    env["PIP_CONFIG_FILE"] = os.devnull  # pip then reads no configuration file at all
    cmd = [sys.executable, "-m", "pip", "install", "--dry-run", "--quiet", "--report", "-"]
    cmd += ["--no-deps", "--ignore-installed", *args]
    done = subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=120)
    version = None
    if done.returncode == 0:
        report = json.loads(done.stdout)
        version = next(i["metadata"]["version"] for i in report["install"])
    return done.returncode, done.stderr, version


def _readme_torch_step() -> list[str]:
    """The pip arguments of the README's test command's torch step, and the index it names."""
    step = next(p for p in _quick_start()[1].split("&&") if "torch" in p and PYTORCH_CPU_INDEX in p)
    words = step.split()
    return words[words.index("install") + 1 :]


def test_the_readmes_torch_step_installs_the_cpu_build(tmp_path):
    args = _readme_torch_step()
    assert f"--index-url {PYTORCH_CPU_INDEX}" in " ".join(args)
    # PyTorch's CPU index, stood in for by a local one that also holds a plain (CUDA) build
    local = _index(tmp_path, ["2.13.0", "2.13.0+cpu"])
    code, err, version = _pip_resolves([local if a == PYTORCH_CPU_INDEX else a for a in args])
    assert code == 0, err
    assert version == "2.13.0+cpu"


def test_the_pin_refuses_pypis_build_and_takes_the_cpu_one(tmp_path):
    (pin,) = [r for r in _torch_pins("test") if r.marker.evaluate(LINUX_X86)]
    spec = f"torch{pin.specifier}"
    pypi = _index(tmp_path / "pypi", ["2.13.0"])
    code, err, _ = _pip_resolves(["--index-url", pypi, spec])
    assert code != 0 and re.search(r"No matching distribution found for torch==2\.13\.0\+cpu", err)
    both = _index(tmp_path / "both", ["2.13.0", "2.13.0+cpu"])
    code, err, version = _pip_resolves(["--index-url", both, spec])
    assert code == 0, err
    assert version == "2.13.0+cpu"
