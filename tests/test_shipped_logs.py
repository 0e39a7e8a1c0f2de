"""Every shipped log recorded from the biped remakes byte for byte with the command that
made it: the demonstrator's logs (bash data/record.sh) and the experience logs (bash
data/record_experience.sh; one of them). Both run when LNHD_SLOW is set, as .ci/run does:
their walks do not fit the suite's minute."""

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from conftest import ROOT

EXPERIENCE = sorted((ROOT / "data/experience").glob("*_dd.csv"))


def _on_the_logs_platform() -> None:
    """The logs were recorded on the platform of the committed figures (docs/results/
    platform.md); another machine's PyBullet or C library walks other bits (lnhd_cli.experiments.results)."""
    from lnhd_cli.experiments import results

    if not results.on_reference_platform(ROOT):
        pytest.skip(f"this machine's platform ({results.platform()[:12]}) is not the one the "
                    f"logs were recorded on ({results.reference_platform(ROOT)}): their walks "
                    "differ in the last bits, so they cannot remake byte for byte here")


def _copy_of_the_repo(tmp_path: Path) -> Path:
    """A folder where the record scripts run as in the repo, writing into their own data/."""
    for name in ("robots", "rules"):
        (tmp_path / name).symlink_to(ROOT / name)
    (tmp_path / "data").mkdir()
    for script in ("record.sh", "record_experience.sh"):
        shutil.copy(ROOT / "data" / script, tmp_path / "data" / script)
    return tmp_path


def _run(script: Path, *args: str) -> None:
    env = {**os.environ, "PATH": f"{Path(sys.executable).parent}{os.pathsep}{os.environ['PATH']}"}
    done = subprocess.run(["bash", str(script), *args], capture_output=True, text=True, env=env)
    assert done.returncode == 0, done.stderr


@pytest.mark.skipif(not os.environ.get("LNHD_SLOW"), reason="3 walks of 7 s: set LNHD_SLOW=1 (.ci/run)")
def test_the_demonstrator_logs_remake_byte_for_byte(tmp_path):
    _on_the_logs_platform()
    copy = _copy_of_the_repo(tmp_path)
    _run(copy / "data/record.sh")
    made = sorted(p.name for p in (copy / "data").glob("*.csv"))
    assert made == ["biped_demo_dd.csv", "biped_demo_default_dd.csv", "biped_demo_id.csv"]
    for name in made:
        assert (copy / "data" / name).read_bytes() == (ROOT / "data" / name).read_bytes(), name


def test_every_experience_log_names_its_scenario_and_no_held_out_one_is_shipped():
    script = (ROOT / "data/record_experience.sh").read_text()
    assert len(EXPERIENCE) == 11
    for path in EXPERIENCE:
        scenario = path.name[:-len("_dd.csv")]
        assert not scenario.startswith("heldout_")
        assert f" {scenario}" in script or f"({scenario}" in script
        head = path.read_text().splitlines()[:4]
        assert head[0] == "# kind: DD"
        assert head[1].startswith(f"# source: lnhd train on robots/scenarios/{scenario}.yaml, "
                                  "the kept walk (")
        assert head[3] == "X,DX,IX,swing,Y,DY,IY,sway,phase,foot"


@pytest.mark.skipif(not os.environ.get("LNHD_SLOW"), reason="26 walks: set LNHD_SLOW=1 (.ci/run)")
def test_an_experience_log_remakes_byte_for_byte(tmp_path):
    _on_the_logs_platform()
    copy = _copy_of_the_repo(tmp_path)
    _run(copy / "data/record_experience.sh", "default")
    name = "experience/default_dd.csv"
    assert (copy / "data" / name).read_bytes() == (ROOT / "data" / name).read_bytes()
