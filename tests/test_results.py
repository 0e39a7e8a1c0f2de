"""Results files and the figures README.md and docs/ quote from them (lnhd_cli/experiments/results.py,
docs/cli.md "Results files").

The unit tests fingerprint with a fake probe (milliseconds); the last test checks the
repository itself with the real probe (a few seconds, once per test session).
"""

import pytest

from lnhd_cli.experiments import results
from lnhd_cli.errors import WorkError
from lnhd_cli.experiments.results import Block

from conftest import ROOT

SOURCE = "figures_source.py"
TABLE = "| scenario | error (mm) |\n| --- | --- |\n| default | 10.7 / 10.3 |"


@pytest.fixture
def fake(monkeypatch, tmp_path):
    """A repository in ``tmp_path`` (README.md, docs/, docs/results/, one source file) whose
    fingerprints rest on a fake probe: ``behaviour["walks"]`` is what the code 'walks'. The
    real probe's cache is left alone."""
    behaviour = {"walks": "10.7 10.3", "engine": "0.5", "robots": "12.1 14.0",
                 "platform": "glibc with FMA"}
    monkeypatch.setattr(results, "PROBES", {kind: None for kind in ("walks", "engine")})
    monkeypatch.setattr(results, "MORE_PROBES", {"robots": None})
    monkeypatch.setattr(results, "probe", lambda kind: results.hashlib.sha256(
        behaviour[kind].encode()).hexdigest())
    monkeypatch.setattr(results, "platform", lambda: results.hashlib.sha256(
        behaviour["platform"].encode()).hexdigest())
    monkeypatch.setattr(results, "source_root", lambda: tmp_path)
    (tmp_path / SOURCE).write_text("print('figures')\n")
    (tmp_path / "docs/results").mkdir(parents=True)
    monkeypatch.chdir(tmp_path)
    return behaviour


def write(path, name="biped", blocks=(Block("table", TABLE), Block("time", "3 s.", machine=True)),
          **more):
    results.write_results(path, name, f"python make.py {name}", list(blocks), options={"seed": 0},
                          sources=[SOURCE], title="Figures", probes=("walks",), **more)


def quoting(*parts: str) -> str:
    return "\n".join(["# Doc", "", *parts, "", "The end."]) + "\n"


def quote(block_id: str, text: str, file: str = "docs/results/biped.md") -> str:
    return f"<!-- quote: {file}#{block_id} -->\n\n{text}\n\n<!-- /quote -->"


def check(capsys, *files: str) -> tuple[int, list[str]]:
    """``python -m lnhd_cli.experiments.results check FILES`` in-process: exit code and stderr lines."""
    code = results.main(["check", *files])
    return code, capsys.readouterr().err.splitlines()


# ----------------------------------------------------------------------------- the format
def test_a_results_file_reads_back_as_written(fake, tmp_path):
    write(tmp_path / "docs/results/biped.md")
    text = (tmp_path / "docs/results/biped.md").read_text()
    read = results.read_results(text)
    assert (read.name, read.command, read.options) == ("biped", "python make.py biped", {"seed": 0})
    assert read.blocks == {"table": Block("table", TABLE), "time": Block("time", "3 s.", machine=True)}
    now = results.fingerprint({"seed": 0}, [SOURCE], ("walks",))
    assert read.fingerprint == now.value
    assert list(read.probe) == ["walks"] and now.probe["walks"].startswith(read.probe["walks"])
    assert now.sources[SOURCE].startswith(read.sources[SOURCE])
    assert text.splitlines()[0] == (f"<!-- lnhd results: biped; command: python make.py biped; "
                                    f"fingerprint: {now.value} -->")
    # written again by the same code: the same bytes
    write(tmp_path / "again.md")
    assert (tmp_path / "again.md").read_text() == text


@pytest.mark.parametrize("text, said", [
    ("# no header\n", "<x>:1: not a results file"),
    ("HEADER\n<!-- block: a -->\n1\n", "<x>:3: block a is not closed"),
    ("HEADER\n<!-- block: a -->\n<!-- block: b -->\n", "<x>:4: block b opens inside block a"),
    ("HEADER\n<!-- /block -->\n", "<x>:3: <!-- /block --> without a block"),
])
def test_a_malformed_results_file_is_refused_at_its_line(fake, tmp_path, text, said):
    write(tmp_path / "good.md", blocks=())
    header = "\n".join((tmp_path / "good.md").read_text().splitlines()[:2])
    with pytest.raises(WorkError) as raised:
        results.read_results(text.replace("HEADER", header), "<x>")
    assert str(raised.value).startswith(said)


@pytest.mark.parametrize("text, said", [
    ("<!-- quote: docs/results/a.md -->", "<doc>:1: malformed marker"),
    ("<!-- unchecked: because -->", "<doc>:1: malformed marker"),
    ("<!-- unchecked: machine -->\n<!-- /quote -->", "<doc>:2: <!-- /quote --> closes no quote"),
    ("<!-- unchecked: history 143e332 -->\n<!-- unchecked: machine -->", "<doc>:2: a marker inside"),
    ("<!-- quote: docs/results/a.md#t -->\n", "<doc>:1: the region opened here is not closed"),
])
def test_a_marker_out_of_place_is_refused_at_its_line(text, said):
    with pytest.raises(WorkError) as raised:
        results.regions(text)
    assert str(raised.value).startswith(said)


def test_the_probe_walks_every_part_of_a_walk_in_a_shorter_one():
    """Two steps, the last touchdown and its closing double support, then standing: a change
    at the end of a walk shows in the probe (a probe cut at 1.5 s missed one)."""
    from lnhd_cli.robot.gait import SETTLE
    from lnhd_cli.robot.scenario import load_scenario

    scene = load_scenario("lnhd: 1\ngait: {steps: 8, step_time: 0.6, double_support: 0.12}\n")
    cut = results.probe_scenario(scene)
    assert cut.gait.steps == 2 and cut.gait.step_time == 0.6 and cut.gait.double_support == 0.12
    assert cut.duration == pytest.approx(SETTLE + 3 * 0.6 + 0.4)
    assert cut.with_changes(gait=scene.gait.model_dump(), duration=scene.duration) == scene
    short = load_scenario("lnhd: 1\nduration: 1.0\ngait: {steps: 1}\n")
    assert results.probe_scenario(short) == short


# ----------------------------------------------------------------------------- refresh
def test_refresh_copies_each_block_into_its_quote(fake, tmp_path, capsys):
    write(tmp_path / "docs/results/biped.md")
    doc = tmp_path / "README.md"
    doc.write_text(quoting(quote("table", "| old | table |"), "", "Between.", "",
                           quote("time", "an old time")))
    assert results.main(["refresh", "README.md"]) == 0
    assert capsys.readouterr().err == "README.md: refreshed\n"
    assert doc.read_text() == quoting(quote("table", TABLE), "", "Between.", "", quote("time", "3 s."))
    assert results.main(["refresh", "README.md"]) == 0
    assert capsys.readouterr().err == "README.md: up to date\n"
    assert check(capsys, "README.md") == (0, [])


def test_refresh_leaves_a_quote_of_a_file_not_made_yet_and_says_so(fake, tmp_path, capsys):
    text = quoting(quote("goals", "| goal | met |", file="docs/results/pipeline.md"))
    (tmp_path / "README.md").write_text(text)
    assert results.main(["refresh", "README.md"]) == 0
    assert capsys.readouterr().err == "README.md: up to date; not made yet: docs/results/pipeline.md\n"
    assert (tmp_path / "README.md").read_text() == text


def test_refresh_without_files_refreshes_readme_and_docs(fake, tmp_path, capsys):
    write(tmp_path / "docs/results/biped.md")
    (tmp_path / "README.md").write_text(quoting())
    (tmp_path / "docs/learning.md").write_text(quoting(quote("table", "| old |")))
    assert results.main(["refresh"]) == 0
    assert capsys.readouterr().err == "README.md: up to date\ndocs/learning.md: refreshed\n"
    assert quote("table", TABLE) in (tmp_path / "docs/learning.md").read_text()


# ----------------------------------------------------------------------------- check
def test_check_reports_a_quote_that_differs_from_its_block(fake, tmp_path, capsys):
    write(tmp_path / "docs/results/biped.md")
    (tmp_path / "README.md").write_text(quoting(quote("table", TABLE.replace("10.7", "10.8"))))
    assert check(capsys, "README.md") == (1, [
        "README.md:3: quote of docs/results/biped.md#table: differs from the block (run "
        "`python -m lnhd_cli.experiments.results refresh`)"])


def test_check_reports_a_quote_of_a_missing_file_or_block(fake, tmp_path, capsys):
    write(tmp_path / "docs/results/biped.md")
    (tmp_path / "README.md").write_text(quoting(
        quote("table", TABLE, file="docs/results/pipeline.md"), "", quote("goals", "| a |")))
    assert check(capsys, "README.md") == (1, [
        "README.md:3: quote of docs/results/pipeline.md#table: no such results file",
        "README.md:11: quote of docs/results/biped.md#goals: no such block in docs/results/biped.md"])


def test_check_reports_a_results_file_whose_code_now_walks_otherwise(fake, tmp_path, capsys):
    write(tmp_path / "docs/results/biped.md")
    assert check(capsys, "docs/results/biped.md") == (0, [])
    fake["engine"] = "0.6"  # a part of the probe these figures do not rest on
    assert check(capsys, "docs/results/biped.md") == (0, [])
    fake["walks"] = "10.8 10.3"
    assert check(capsys, "docs/results/biped.md") == (1, [
        "docs/results/biped.md: its figures are not what the current code gives (the probe's "
        "walks (the default start walks the shipped scenarios otherwise) changed): remake it "
        "with `python make.py biped`, then run `python -m lnhd_cli.experiments.results refresh`"])


def test_figures_made_on_another_platform_are_checked_but_for_their_walks(fake, tmp_path, capsys):
    results.write_results(tmp_path / "docs/results/biped.md", "biped", "python make.py biped",
                          [Block("table", TABLE)], options={"seed": 0}, sources=[SOURCE],
                          title="Figures", probes=("walks", "engine"))
    (tmp_path / "README.md").write_text(quoting())
    made_on = results.read_results((tmp_path / "docs/results/biped.md").read_text()).platform
    fake["platform"], fake["walks"] = "glibc without FMA", "10.9 10.1"  # its walks: other bits
    assert check(capsys, "docs/results/biped.md") == (0, [])
    here = results.platform()[:12]
    assert check(capsys) == (0, [
        f"note: docs/results/biped.md: made on platform {made_on}, this machine's is {here}: its "
        "probe's walks are not checked bit for bit here (the start, the engine, the inputs and "
        "the sources are)"])
    fake["engine"] = "0.6"  # what does not walk is still checked
    assert check(capsys, "docs/results/biped.md") == (1, [
        "docs/results/biped.md: its figures are not what the current code gives (the probe's "
        "engine (a shipped rule base infers otherwise) changed): remake it with `python make.py "
        "biped`, then run `python -m lnhd_cli.experiments.results refresh`"])


def test_figures_of_two_platforms_mixed_are_a_problem(fake, tmp_path, capsys):
    (tmp_path / "README.md").write_text(quoting())
    results.main(["platform"])
    capsys.readouterr()
    reference = results.reference_platform(tmp_path)
    assert reference == results.platform()[:12] and results.on_reference_platform(tmp_path)
    fake["platform"] = "another C library"
    write(tmp_path / "docs/results/biped.md")
    assert not results.on_reference_platform(tmp_path)
    code, said = check(capsys)
    assert code == 1 and said[0] == (
        f"docs/results/biped.md: made on platform {results.platform()[:12]}, the other figures on "
        f"{reference} (docs/results/platform.md): remake it on their platform, or remake them all "
        "on this one"), said


def test_probe_prints_every_part_and_the_platform(fake, capsys):
    assert results.main(["probe"]) == 0
    said = results.json.loads(capsys.readouterr().out)
    assert said == {"walks": results.probe("walks"), "engine": results.probe("engine"),
                    "robots": results.probe("robots"), "platform": results.platform()}


def test_the_test_robots_part_counts_only_in_the_files_that_name_it(fake, tmp_path, capsys):
    """A results file rests on the shipped biped's parts unless it names more: the test
    robots' part (tests/ is not in a wheel) moves the figures of the files that name it."""
    results.write_results(tmp_path / "docs/results/biped.md", "biped", "python make.py biped",
                          [Block("table", TABLE)], options={}, sources=[SOURCE], title="Figures",
                          probes=("walks", "engine"))
    results.write_results(tmp_path / "docs/results/robots.md", "robots", "python make.py robots",
                          [Block("table", TABLE)], options={}, sources=[SOURCE], title="Figures",
                          probes=("walks", "engine", "robots"))
    parts = (tmp_path / "docs/results/biped.md").read_text().splitlines()[1]
    assert parts.startswith("<!-- fingerprint of: probe engine ") and "robots" not in parts
    fake["robots"] = "12.1 14.1"
    code, said = check(capsys, "docs/results/biped.md", "docs/results/robots.md")
    assert code == 1 and said == [
        "docs/results/robots.md: its figures are not what the current code gives (the probe's "
        "robots (the test robots walk or train otherwise) changed): remake it with `python "
        "make.py robots`, then run `python -m lnhd_cli.experiments.results refresh`"], said


def test_check_says_to_copy_the_results_file_lnhd_pipeline_writes(fake, tmp_path, capsys):
    path = tmp_path / "docs/results/pipeline.md"
    results.write_results(path, "pipeline", "lnhd pipeline --out runs/pipeline", [], options={},
                          sources=[SOURCE], title="Figures", probes=("walks",))
    fake["walks"] = "10.8 10.3"
    code, said = check(capsys, "docs/results/pipeline.md")
    assert code == 1 and said[0].endswith(
        "remake it with `lnhd pipeline --out runs/pipeline` and copy the results.md it writes to "
        "docs/results/pipeline.md, then run `python -m lnhd_cli.experiments.results refresh`"), said


def test_check_reports_a_results_file_whose_writing_code_changed(fake, tmp_path, capsys):
    write(tmp_path / "docs/results/biped.md")
    (tmp_path / SOURCE).write_text("print('other figures')\n")
    code, said = check(capsys, "docs/results/biped.md")
    assert code == 1 and f"(the source of {SOURCE} changed)" in said[0], said


def test_check_reports_an_edited_fingerprint(fake, tmp_path, capsys):
    path = tmp_path / "docs/results/biped.md"
    write(path)
    value = results.read_results(path.read_text()).fingerprint
    path.write_text(path.read_text().replace(value, "0" * 64))
    code, said = check(capsys, "docs/results/biped.md")
    assert code == 1 and "(the fingerprint (the header was edited) changed)" in said[0], said


def test_the_repository_check_finds_a_table_of_figures_outside_every_region(fake, tmp_path, capsys):
    write(tmp_path / "docs/results/biped.md")
    (tmp_path / "README.md").write_text(quoting(
        quote("table", TABLE), "", "<!-- unchecked: machine -->", "", "| run | time |",
        "| --- | --- |", "| pipeline | 895 s, 1.9x |", "", "<!-- /unchecked -->", "",
        "| key | default |", "| --- | --- |", "| sigma0 | 0.002 |", "",  # parameters: no figures
        "| scenario | after learning (mm) |", "| --- | --- |", "| default | 12.52 |"))
    (tmp_path / "docs/biped.md").write_text(quoting("| robot | change |", "| --- | --- |",
                                                    "| kid | -28 % / -45 % |"))
    assert check(capsys) == (1, [
        "README.md:23: a table of measured figures in no quote and no unchecked region: "
        "| scenario | after learning (mm) |",
        "docs/biped.md:3: a table of measured figures in no quote and no unchecked region: "
        "| robot | change |"])


def test_the_repository_check_passes_on_quotes_and_labelled_regions(fake, tmp_path, capsys):
    write(tmp_path / "docs/results/biped.md")
    (tmp_path / "README.md").write_text(quoting(
        quote("table", TABLE), "", "<!-- unchecked: history 143e332 -->", "",
        "| task | cost (mm) |", "| --- | --- |", "| heldout_load | 12.5 |", "",
        "<!-- /unchecked -->"))
    assert check(capsys) == (0, [])
    fake["walks"] = "11.0 10.3"
    code, said = check(capsys)
    assert code == 1 and said[0].startswith("docs/results/biped.md: its figures are not"), said


def test_a_malformed_marker_is_one_error_line(fake, tmp_path, capsys):
    (tmp_path / "README.md").write_text(quoting("<!-- quote: nowhere -->"))
    assert check(capsys, "README.md") == (1, ["error: README.md:3: malformed marker: "
                                              "<!-- quote: nowhere -->"])


def test_compare_names_the_blocks_whose_figures_differ_machine_blocks_aside(fake, tmp_path, capsys):
    write(tmp_path / "one.md")
    write(tmp_path / "two.md", blocks=(Block("table", TABLE.replace("10.3", "10.4")),
                                       Block("time", "4 s.", machine=True)))
    assert results.main(["compare", "one.md", "one.md"]) == 0
    assert results.main(["compare", "two.md", "one.md"]) == 1
    assert capsys.readouterr().err == "block table differs\n"


# ----------------------------------------------------------------------------- the repository
@pytest.fixture(scope="session")
def repository_problems() -> list[str]:
    """The check of this repository with the real probe (a few seconds of walks and a short
    training run), once per session."""
    return results.check_repository(ROOT)


def test_every_figure_readme_and_docs_quote_is_what_the_current_code_gives(repository_problems):
    """Each committed docs/results file's fingerprint is the current code's, each quote in
    README.md and docs/*.md is its block verbatim, and no table of measured figures stands
    outside a quote or an unchecked region. A failure says what to remake and how
    (docs/cli.md, "Results files")."""
    assert sorted(p.name for p in (ROOT / results.RESULTS_FOLDER).glob("*.md"))
    quoted = [r for path in results.quoting_files(ROOT)
              for r in results.regions(path.read_text(), path.name) if r.kind == "quote"]
    assert quoted, "README.md and docs/ quote no results file"
    assert repository_problems == [], "\n".join(repository_problems)


def test_the_walks_behind_the_figures_are_checked_bit_for_bit_on_this_platform():
    """On a machine whose C library, numpy or PyBullet computes other bits than the one that
    made the figures (results.platform), the walks cannot be compared bit for bit: the check
    above compares the rest, and this test says so instead of failing."""
    notes = results.not_checked(ROOT)
    if notes:
        pytest.skip("this machine's platform is not the figures': " + "; ".join(notes[:1])
                    + (f" (and {len(notes) - 1} more files)" if len(notes) > 1 else ""))
    assert results.on_reference_platform(ROOT)
