"""benchmarks/learners.py: its learner specs and when it reuses a run (the runs themselves are
benchmarks/knowledge.py's, walked by hand)."""

import json
import sys

from conftest import ROOT

sys.path.insert(0, str(ROOT / "benchmarks"))

import learners  # noqa: E402


def test_a_learner_spec_names_a_label_a_learner_and_its_settings():
    assert learners.parse_learner("garic") == ("garic", "garic", [])
    assert learners.parse_learner("wide=garic:widen=true,max_step=0.008") == (
        "wide", "garic", ["widen=true", "max_step=0.008"])
    assert learners.parse_learner("random_search:noise=0.2") == (
        "random_search", "random_search", ["noise=0.2"])


def test_a_run_is_reused_only_with_the_same_arguments_on_the_same_code(tmp_path):
    path = tmp_path / "garic.json"
    wanted = {"task": ["payload"], "start": ["lnhd=rules/start"], "seeds": 2, "walks": 3,
              "learner": "garic", "set": [], "heldout": False}
    code = learners.code_digest()
    assert len(code) == 64 and code == learners.code_digest()
    assert not learners.same_run(path, wanted, code)  # nothing there
    path.write_text(json.dumps({"args": {**wanted, "workers": 1, "out": str(path)}}))
    assert not learners.same_run(path, wanted, code)  # no stamp: made on unknown code
    path.with_suffix(".code").write_text(code)
    assert learners.same_run(path, wanted, code)  # the workers do not matter
    assert not learners.same_run(path, {**wanted, "seeds": 3}, code)
    assert not learners.same_run(path, wanted, "0" * 64)
