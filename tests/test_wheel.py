"""The wheel carries rules/, data/, robots/ and sweeps/, and lnhd finds them there."""

import os
import shutil
import subprocess
import sys
import zipfile

import pytest

from conftest import ROOT

SHIPPED = ("rules", "data", "robots", "sweeps")


def _shipped_files() -> set[str]:
    return {p.relative_to(ROOT).as_posix() for folder in SHIPPED for p in (ROOT / folder).rglob("*")
            if p.is_file() and "__pycache__" not in p.parts and p.suffix != ".pyc"}


@pytest.fixture(scope="module")
def wheel(tmp_path_factory):
    """A wheel built from a copy of the source tree (the build leaves the tree as it was)."""
    pytest.importorskip("setuptools")
    tree = tmp_path_factory.mktemp("src")
    for name in ("pyproject.toml", "setup.py", "MANIFEST.in", "README.md"):
        shutil.copy(ROOT / name, tree / name)
    for folder in ("lnhd_cli", *SHIPPED):
        shutil.copytree(ROOT / folder, tree / folder, ignore=shutil.ignore_patterns("__pycache__"))
    out = tmp_path_factory.mktemp("wheel")
    done = subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation",
                           "--quiet", "-w", str(out), str(tree)], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    (path,) = out.glob("lnhd-*.whl")
    return path


def test_the_wheel_carries_every_shipped_file(wheel):
    names = set(zipfile.ZipFile(wheel).namelist())
    expected = {f"lnhd_cli/_shipped/{name}" for name in _shipped_files()}
    assert expected and expected <= names
    assert "lnhd_cli/shipped.py" in names
    assert not any(name.startswith(("rules/", "data/", "robots/", "sweeps/")) for name in names)


def test_installed_from_the_wheel_lnhd_finds_its_files_from_any_folder(wheel, tmp_path):
    site = tmp_path / "site"
    zipfile.ZipFile(wheel).extractall(site)
    empty = tmp_path / "empty"
    empty.mkdir()
    script = (
        "from lnhd_cli.shipped import shipped_path\n"
        "from lnhd_cli.robot.scenario import load_scenario, Scenario\n"
        "from lnhd_cli.fuzzy.rulebase import load_rule_base\n"
        "p = shipped_path('robots/scenarios/payload.yaml')\n"
        "s = load_scenario(p.read_text(), str(p), p.parent)\n"
        "print(p); print(s.robot); print(Scenario().robot)\n"
        "load_rule_base(shipped_path('rules/sagittal_expert.yaml').read_text())\n")
    env = {**os.environ, "PYTHONPATH": str(site)}
    done = subprocess.run([sys.executable, "-c", script], cwd=empty, env=env, capture_output=True,
                          text=True)
    assert done.returncode == 0, done.stderr
    scenario, robot, default_robot = done.stdout.splitlines()
    installed = site / "lnhd_cli" / "_shipped"
    assert scenario == str(installed / "robots" / "scenarios" / "payload.yaml")
    assert robot == default_robot == str(installed / "robots" / "urdf" / "biped.urdf")
