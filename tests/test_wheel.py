"""The wheel carries rules/, data/, robots/ and sweeps/, lnhd finds them there, and a user of the
installed wheel can follow the README and the docs that hold its longer examples: `lnhd examples
DIR` writes the shipped folders into DIR, and every example of those files runs from there.

One wheel is built and installed (``pip install --target`` into an empty folder: its ``lnhd``
script on PATH, the dependencies from this environment) for all the checks.
"""

import os
import re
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


@pytest.fixture(scope="module")
def installed(wheel, tmp_path_factory):
    """The wheel installed into an empty folder; the environment that runs its ``lnhd``."""
    target = tmp_path_factory.mktemp("target")
    done = subprocess.run([sys.executable, "-m", "pip", "install", "--no-deps", "--no-index", "--quiet",
                           "--target", str(target), str(wheel)], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert (target / "bin" / "lnhd").exists()
    env = {**os.environ, "PYTHONPATH": str(target), "MPLBACKEND": "Agg",
           "PATH": f"{target / 'bin'}{os.pathsep}{os.environ['PATH']}"}
    return target, env


def test_the_wheel_carries_every_shipped_file(wheel):
    names = set(zipfile.ZipFile(wheel).namelist())
    expected = {f"lnhd_cli/_shipped/{name}" for name in _shipped_files()}
    assert expected and expected <= names
    assert "lnhd_cli/shipped.py" in names
    assert not any(name.startswith(("rules/", "data/", "robots/", "sweeps/")) for name in names)


def test_installed_from_the_wheel_lnhd_finds_its_files_from_any_folder(installed, tmp_path):
    site, env = installed
    script = (
        "from lnhd_cli.shipped import shipped_path\n"
        "from lnhd_cli.robot.scenario import load_scenario, Scenario\n"
        "from lnhd_cli.fuzzy.rulebase import load_rule_base\n"
        "p = shipped_path('robots/scenarios/payload.yaml')\n"
        "s = load_scenario(p.read_text(), str(p), p.parent)\n"
        "print(p); print(s.robot); print(Scenario().robot)\n"
        "load_rule_base(shipped_path('rules/sagittal_expert.yaml').read_text())\n")
    done = subprocess.run([sys.executable, "-c", script], cwd=tmp_path, env=env, capture_output=True,
                          text=True)
    assert done.returncode == 0, done.stderr
    scenario, robot, default_robot = done.stdout.splitlines()
    packaged = site / "lnhd_cli" / "_shipped"
    assert scenario == str(packaged / "robots" / "scenarios" / "payload.yaml")
    assert robot == default_robot == str(packaged / "robots" / "urdf" / "biped.urdf")


# ----------------------------------------------------------------------------- the README, from DIR
# The README's examples, and those of the docs its examples moved to (the README's tour at
# length, interchange, sweeps), in this order: a later file may use what an earlier one wrote.
EXAMPLE_FILES = ("README.md", "docs/tour.md", "docs/interchange.md", "docs/sweeps.md")
# The long examples as written train or sweep for minutes; these options, added to
# the command (the last value of an option wins), keep the same commands to seconds.
SHORT_SCENARIO = "lnhd: 1\nduration: 1.5\ngait: {steps: 1}\n"
CHEAP = ("lnhd() { case \"$1\" in\n"
         "  train) command lnhd \"$@\" --trials 1 --scenario short.yaml ;;\n"
         "  pipeline) command lnhd \"$@\" --quick --seeds 1 --trials 1 --workers 1 ;;\n"
         "  sweep) command lnhd \"$@\" --quick ;;\n"
         "  *) command lnhd \"$@\" ;;\n"
         "esac; }\nset -eo pipefail\n")
SHIPPED_FOLDER = re.compile(r"(?<![\w/])(?:rules|data|robots|sweeps)/")


def _example_text() -> str:
    """README.md and the docs of :data:`EXAMPLE_FILES`, one after the other."""
    return "\n".join((ROOT / name).read_text() for name in EXAMPLE_FILES)


def readme_examples() -> list[str]:
    """The ``lnhd`` command lines of the indented code blocks of README.md and the docs of
    :data:`EXAMPLE_FILES`, in order, continued lines joined and comments dropped; the ones that
    need the repository (tests/) or Ray are left out. Every line that names a shipped folder is
    among them."""
    blocks = re.findall(r"(?:^(?: {4}.*)?\n)+", re.sub(r"```.*?```", "", _example_text(), flags=re.S),
                        re.M)
    commands = []
    for block in blocks:
        joined = re.sub(r"\\\n\s*", "", "\n".join(line[4:] for line in block.splitlines()))
        for line in joined.splitlines():
            line = re.sub(r"\s+#.*$", "", line).strip()
            if line.startswith("lnhd ") and "tests/" not in line and "--backend ray" not in line:
                commands.append(line)
    return commands


def test_the_readme_examples_name_the_shipped_folders():
    commands = readme_examples()
    assert len(commands) >= 18 and sum(bool(SHIPPED_FOLDER.search(c)) for c in commands) >= 15
    # the README's own tour is among them, not only the docs'
    own = [c for c in commands if c in (ROOT / "README.md").read_text()]
    assert len(own) >= 7 and sum(bool(SHIPPED_FOLDER.search(c)) for c in own) >= 6
    left_out = [line for line in _example_text().splitlines()
                if SHIPPED_FOLDER.search(line) and line.startswith("    ") and " lnhd " in f" {line}"
                and not any(line.strip().split("#")[0].strip().rstrip("\\").strip() in c for c in commands)]
    assert all("--backend ray" in line or "tests/" in line for line in left_out), left_out


@pytest.mark.skipif(not os.environ.get("LNHD_SLOW"),
                    reason="the README's tour, installed, takes a sixth of the minute: set "
                           "LNHD_SLOW=1 (.ci/run)")
def test_from_an_examples_folder_every_readme_example_runs(installed, tmp_path):
    """The README's own examples (its tour), from an examples folder; the docs' examples too
    (below). Both under LNHD_SLOW (.ci/run sets it): they would take a third of the minute."""
    _examples_run(installed, tmp_path, [c for c in readme_examples()
                                        if c in (ROOT / "README.md").read_text()])


@pytest.mark.skipif(not os.environ.get("LNHD_SLOW"),
                    reason="the docs' 20 examples take half a minute: set LNHD_SLOW=1 (.ci/run)")
def test_from_an_examples_folder_every_example_of_the_readme_and_the_docs_runs(installed, tmp_path):
    _examples_run(installed, tmp_path, readme_examples())


def _examples_run(installed, tmp_path, examples: list[str]) -> None:
    _, env = installed
    folder = tmp_path / "examples"

    def lnhd(*args, cwd=tmp_path):
        return subprocess.run(["lnhd", *args], cwd=cwd, env=env, capture_output=True, text=True, timeout=300)

    done = lnhd("examples", str(folder))
    assert done.returncode == 0, done.stderr
    assert sorted(p.relative_to(folder).as_posix() for p in folder.rglob("*") if p.is_file()) == \
        sorted(_shipped_files())
    (folder / "short.yaml").write_text(SHORT_SCENARIO)
    help_example = lnhd("--help").stdout.split("Example:", 1)[1].strip().split("\n")[0]
    for line in [help_example] + examples:
        done = subprocess.run(["bash", "-c", CHEAP + line], cwd=folder, env=env, capture_output=True,
                              text=True, timeout=300)
        assert done.returncode == 0, f"{line}\n{done.stderr}"
        assert "no such file" not in done.stderr, line
    # run again, it writes nothing and says so; a changed file is kept unless asked
    (folder / "rules" / "evaluation.yaml").write_text("mine\n")
    done = lnhd("examples", "examples")
    assert (done.returncode, done.stderr) == (
        2, "error: examples examples: holds other versions of rules/evaluation.yaml (--overwrite replaces them)\n")
    assert (folder / "rules" / "evaluation.yaml").read_text() == "mine\n"
    done = lnhd("examples", "examples", "--overwrite")
    assert done.returncode == 0 and done.stderr.startswith(f"1 file written into examples (")
    assert (folder / "rules" / "evaluation.yaml").read_bytes() == (ROOT / "rules/evaluation.yaml").read_bytes()
