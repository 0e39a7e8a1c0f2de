"""Results files: the figures a command produces, with the fingerprint of the code and the
inputs that produced them, so that README.md and docs/ can quote them and a test can tell
when a quoted figure is no longer what the code gives (docs/cli.md, "Results files").

A results file is Markdown::

    <!-- lnhd results: NAME; command: CMD; fingerprint: SHA256 -->
    <!-- fingerprint of: probe PART D, ...; inputs I; sources PATH D, ...; options {JSON} -->
    # ...prose...
    <!-- block: ID -->
    ...a table or a paragraph...
    <!-- /block -->

(a block whose figures depend on the machine, a wall time, is ``<!-- block: ID; machine
-->``). A file that quotes a block holds it verbatim between ``<!-- quote: PATH#ID -->``
(PATH: the results file, under docs/results/) and ``<!-- /quote -->``; figures that cannot be checked stand
between ``<!-- unchecked: machine -->`` (speed) or ``<!-- unchecked: history COMMIT -->``
(a measurement of code that is gone, labelled with its commit) and ``<!-- /unchecked -->``.

The fingerprint (:func:`fingerprint`) is the sha256 of four parts: a behavioural probe of
the code (:func:`probe`: the default start built from its sources, its walks of every
shipped scenario cut to two steps and the standing after them, a short training run, the
engine on every shipped rule base; and, where a file names it, the test robots' walks and a
short training on one of them), the bytes of the shipped inputs (not their generator
scripts), the source of the modules that write the figures, and the options that
choose them (seeds, walks). ``python -m lnhd_cli.experiments.results refresh FILE...`` copies the blocks
into the quotes; ``check FILE...`` lists what is out of date.
"""

from __future__ import annotations

import functools
import hashlib
import itertools
import json
import re
import sys
from dataclasses import dataclass, field
from pathlib import Path

RESULTS_FOLDER = "docs/results"
HOW = 'docs/cli.md ("Results files")'  # where a results file sends its reader
# each probe walk: the scenario's first PROBE_STEPS steps, then PROBE_STANDING s of standing,
# so that it passes every part of a walk (settle, steps, the last touchdown and the closing
# double support, standing) in a third of the time
PROBE_STEPS = 2
PROBE_STANDING = 0.4
PROBE_TRAINING = {"scenario": "payload", "trials": 3, "seed": 0, "feedback": "fuzzy",
                  "learn": "all"}
PROBE_GRID = 7  # points per input of the engine probe (the range and a tenth beyond each end)
DIGITS = 8  # significant digits of a probed figure: far finer than any quoted one

HEADER = re.compile(r"^<!-- lnhd results: (?P<name>[\w.-]+); command: (?P<command>.+?); "
                    r"fingerprint: (?P<fingerprint>[0-9a-f]{64}) -->$")
PARTS = re.compile(r"^<!-- fingerprint of: probe (?P<probe>[a-z]+ [0-9a-f]+(, [a-z]+ [0-9a-f]+)*); "
                   r"inputs (?P<inputs>[0-9a-f]+|none); "
                   r"sources (?P<sources>.*?); options (?P<options>\{.*\})"
                   r"(; platform (?P<platform>[0-9a-f]+))? -->$")
BLOCK = re.compile(r"^<!-- block: (?P<id>[\w.-]+)(?P<machine>; machine)? -->$")
BLOCK_END = "<!-- /block -->"
QUOTE = re.compile(r"^<!-- quote: (?P<path>[\w./-]+\.md)#(?P<id>[\w.-]+) -->$")
QUOTE_END = "<!-- /quote -->"
UNCHECKED = re.compile(r"^<!-- unchecked: (?P<reason>machine|history [0-9a-f]{7,40}) -->$")
UNCHECKED_END = "<!-- /unchecked -->"


# ----------------------------------------------------------------------------- fingerprint
def _number(value) -> str:
    """A figure as the probe records it: DIGITS significant digits (a last-bit difference
    between machines does not count)."""
    if value is None or isinstance(value, (bool, int, str)):
        return str(value)
    return f"{float(value):.{DIGITS}g}"


def probe_scenario(scene):
    """``scene`` shortened for the probe: PROBE_STEPS steps and PROBE_STANDING s after them."""
    from lnhd_cli.robot.gait import SETTLE

    gait = scene.gait.model_copy(update={"steps": min(scene.gait.steps, PROBE_STEPS)})
    end = SETTLE + (gait.steps + 1) * gait.step_time + PROBE_STANDING
    return scene.with_changes(gait=gait.model_dump(), duration=min(scene.duration, end))


def _load_probe_scenario(path: Path):
    from lnhd_cli.robot.scenario import load_scenario

    return probe_scenario(load_scenario(path.read_text(), str(path), path.parent))


def _walk_line(name: str, scene, rule_bases) -> str:
    """One probe walk of ``scene`` with ``rule_bases``: its figures after the scenario's name."""
    from lnhd_cli.robot.controllers import FuzzyController
    from lnhd_cli.robot.simulate import walk

    walker, _ = walk(scene, FuzzyController(rule_bases))
    m = walker.metrics()
    return name + " " + " ".join(_number(m[k]) for k in (
        "zmp_rms_x_m", "zmp_rms_y_m", "zmp_peak_x_m", "zmp_peak_y_m", "fell", "steps_taken",
        "distance_walked_m"))


def _training_lines(rule_bases, scene) -> list[str]:
    """A short training run (:data:`PROBE_TRAINING`'s settings) of ``rule_bases`` on
    ``scene``: its learning curve, the walk kept and the learned rules."""
    from lnhd_cli.fuzzy.rulebase import load_rule_base
    from lnhd_cli.learning.train import TrainingOptions, build_trainer
    from lnhd_cli.shipped import shipped_path

    p = PROBE_TRAINING
    evaluation = load_rule_base(shipped_path("rules/evaluation.yaml").read_text())
    options = TrainingOptions(feedback=p["feedback"], learn=p["learn"], seed=p["seed"],
                              trials=p["trials"])
    trainer = build_trainer(rule_bases, scene, options, evaluation=evaluation).fit()
    lines = [" ".join(f"{k}={_number(v)}" for k, v in sorted(row.items())) for row in trainer.curve_]
    return lines + [f"kept {trainer.kept_trial_}"] + [b.to_yaml() for b in trainer.learned_rule_bases_]


def _probe_walks(start) -> list[str]:
    """The default start on every shipped scenario (:func:`probe_scenario`): its figures."""
    from lnhd_cli.knowledge.start import scaled_for_robot
    from lnhd_cli.shipped import shipped_path

    lines = []
    for path in sorted(shipped_path("robots/scenarios").glob("*.yaml")):
        scene = _load_probe_scenario(path)
        lines.append(_walk_line(path.name, scene, scaled_for_robot(start, scene.biped)))
    return lines


def _probe_training(start) -> list[str]:
    """A short training run from the default start: its learning curve and learned rules."""
    from lnhd_cli.shipped import shipped_path

    path = shipped_path(f"robots/scenarios/{PROBE_TRAINING['scenario']}.yaml")
    return _training_lines(start, _load_probe_scenario(path))


def _probe_engine() -> list[str]:
    """Every shipped rule base on a fixed grid of its inputs (clipping included)."""
    import numpy as np

    from lnhd_cli.fuzzy.engine import Engine
    from lnhd_cli.fuzzy.rulebase import load_rule_base
    from lnhd_cli.shipped import shipped_files, shipped_path

    lines = []
    for name in shipped_files():
        if not (name.startswith("rules/") and name.endswith(".yaml")):
            continue
        base = load_rule_base(shipped_path(name).read_text(), name)
        axes = [np.linspace(lo - 0.1 * (hi - lo), hi + 0.1 * (hi - lo), PROBE_GRID)
                for lo, hi in (v.range for v in base.inputs.values())]
        grid = np.array(list(itertools.product(*axes)))
        lines.append(name + " " + " ".join(_number(v) for v in Engine(base)(grid)))
    return lines


TEST_ROBOTS = "tests/robots"  # the test robots (robots/make_test_robots.py), in a checkout
PROBE_ROBOT_SCENARIO = "order_payload"  # the test robot scenario the probe trains on, as PROBE_TRAINING


def _probe_robots() -> list[str]:
    """The test robots, which the shipped biped's probe cannot stand for (the numerical IK,
    another joint order, cylinder, two-box and mesh feet, a robot file): each walks its
    default scenario from the start lnhd picks for it, cut by :func:`probe_scenario`, and
    ``order`` trains a few walks on its payload (a change that moves only their walks moved
    docs/results/robots.md unseen before this part existed)."""
    from lnhd_cli.errors import WorkError
    from lnhd_cli.knowledge.start import start_for

    folder = source_root() / TEST_ROBOTS
    scenarios = sorted(folder.glob("*_default.yaml"))
    if not scenarios:
        raise WorkError(f"the probe's test robots are missing ({folder}: no *_default.yaml; "
                        "python robots/make_test_robots.py makes them)")
    lines = []
    for path in scenarios:
        scene = _load_probe_scenario(path)
        lines.append(_walk_line(path.name, scene, start_for(scene.biped)[0]))
    scene = _load_probe_scenario(folder / f"{PROBE_ROBOT_SCENARIO}.yaml")
    return lines + _training_lines(start_for(scene.biped)[0], scene)


@functools.lru_cache(maxsize=1)
def _probe_start() -> tuple:
    """The default start built from its sources (``knowledge/start.py``), not read from
    ``rules/start/``: a change in extraction or fusion shows even before the files are remade."""
    from lnhd_cli.knowledge.start import build_start

    return tuple(part.ufrb for part in build_start())


# what the probe runs, by part: a results file names the parts its figures rest on
PROBES = {
    "start": lambda: [b.to_yaml() for b in _probe_start()],
    "walks": lambda: _probe_walks(list(_probe_start())),
    "training": lambda: _probe_training(list(_probe_start())),
    "engine": _probe_engine,
}
# parts a results file names only where its figures rest on them (not by default: they read
# tests/, which an installed wheel lacks); figures of the test robots add "robots"
MORE_PROBES = {"robots": _probe_robots}


def probe_parts() -> dict:
    """Every part of the probe, by name: :data:`PROBES`, then :data:`MORE_PROBES`."""
    return {**PROBES, **MORE_PROBES}


PROBE_SAYS = {"start": "the default start built from its sources is other rules",
              "walks": "the default start walks the shipped scenarios otherwise",
              "training": "a short training run learns otherwise",
              "engine": "a shipped rule base infers otherwise",
              "robots": "the test robots walk or train otherwise"}


@functools.lru_cache(maxsize=None)
def probe(kind: str) -> str:
    """The digest of one part of the behavioural probe (:data:`PROBES`), computed once per
    process (all four about 4 s of CPU): ``start`` the default start built from its sources,
    ``walks`` its walks of every shipped scenario cut by :func:`probe_scenario`, ``training``
    a short training run from it, ``engine`` every shipped rule base on a grid of its inputs."""
    return hashlib.sha256("\n".join(probe_parts()[kind]()).encode()).hexdigest()


# the probe's parts that walk, and so rest on the platform's bits as well as on lnhd's code
SIMULATED = ("walks", "training", "robots")


@functools.lru_cache(maxsize=1)
def platform() -> str:
    """The digest of what this machine computes below lnhd, none of lnhd's code in it: the C
    library's mathematics (glibc picks FMA versions where the CPU has FMA), numpy's
    elementwise arithmetic and reductions, and a PyBullet world (a box on two jointed feet,
    dropped and driven for 2 s). Two machines with one platform digest walk lnhd's walks bit
    for bit; on another one the walks (and :data:`SIMULATED`) cannot be checked bit for bit,
    only at the precision their sensitivity allows (see docs/biped.md,
    "Same walks on every machine"). BLAS is not in it: nothing on a walk's path calls it
    (lnhd_cli/numerics.py)."""
    import math
    import struct

    import numpy as np

    from lnhd_cli.robot.bullet import pybullet

    digest = hashlib.sha256()
    xs = [((k * 7919) % 20011) / 997.0 - 10.0 for k in range(2000)]
    for function in (math.sin, math.cos, math.tan, math.atan, math.exp):
        digest.update(struct.pack(f"{len(xs)}d", *map(function, xs)))
    for values in ([math.atan2(x, 1.5) for x in xs], [math.acos(x / 11.0) for x in xs],
                   [math.log1p(abs(x)) for x in xs], [math.sqrt(abs(x)) for x in xs]):
        digest.update(struct.pack(f"{len(xs)}d", *values))
    table = np.array(xs).reshape(40, 50)
    for values in (table.sum(axis=0), table.sum(axis=1), (table * table).sum(axis=1),
                   np.cumsum(table, axis=1), np.interp(np.linspace(-12, 12, 301),
                                                       np.sort(table[0]), table[1]),
                   np.hypot(table[0], table[1])):
        digest.update(np.ascontiguousarray(values, dtype=float).tobytes())
    p = pybullet()
    cid = p.connect(p.DIRECT)
    try:
        p.setPhysicsEngineParameter(fixedTimeStep=1 / 240, deterministicOverlappingPairs=1,
                                    physicsClientId=cid)
        p.setGravity(0, 0, -9.81, physicsClientId=cid)
        ground = p.createMultiBody(0, p.createCollisionShape(p.GEOM_PLANE, physicsClientId=cid),
                                   physicsClientId=cid)
        body = p.createCollisionShape(p.GEOM_BOX, halfExtents=[0.1, 0.08, 0.05], physicsClientId=cid)
        foot = p.createCollisionShape(p.GEOM_BOX, halfExtents=[0.06, 0.03, 0.01], physicsClientId=cid)
        box = p.createMultiBody(
            2.0, body, basePosition=[0, 0, 0.2], linkMasses=[0.3, 0.3],
            linkCollisionShapeIndices=[foot, foot], linkVisualShapeIndices=[-1, -1],
            linkPositions=[[0, 0.05, -0.12], [0, -0.05, -0.12]], linkOrientations=[[0, 0, 0, 1]] * 2,
            linkInertialFramePositions=[[0, 0, 0]] * 2,
            linkInertialFrameOrientations=[[0, 0, 0, 1]] * 2, linkParentIndices=[0, 0],
            linkJointTypes=[p.JOINT_REVOLUTE] * 2, linkJointAxis=[[0, 1, 0], [1, 0, 0]],
            physicsClientId=cid)
        for k in range(480):
            p.setJointMotorControlArray(box, [0, 1], p.POSITION_CONTROL, targetPositions=[
                0.2 * math.sin(k / 30.0), 0.1 * math.cos(k / 20.0)], forces=[5.0, 5.0],
                physicsClientId=cid)
            p.stepSimulation(physicsClientId=cid)
            position, orientation = p.getBasePositionAndOrientation(box, physicsClientId=cid)
            digest.update(struct.pack("7d", *position, *orientation))
            for c in p.getContactPoints(box, ground, physicsClientId=cid):
                digest.update(struct.pack("4d", c[9], *c[6]))
    finally:
        p.disconnect(physicsClientId=cid)
    return digest.hexdigest()


GENERATORS = (".py", ".sh")  # shipped scripts that make inputs (robots/make_biped.py, ...)


@functools.lru_cache(maxsize=1)
def inputs_digest() -> str:
    """The digest of every shipped input (rules/, data/, robots/, sweeps/), names and bytes,
    but the scripts that made them (:data:`GENERATORS`): no walk reads a generator, and what
    one makes is here by its bytes (a new test robot in robots/make_test_robots.py changed
    every results file's fingerprint, no figure but its own)."""
    from lnhd_cli.shipped import shipped_files, shipped_root

    digest = hashlib.sha256()
    root = shipped_root()
    for name in shipped_files():
        if name.endswith(GENERATORS):
            continue
        digest.update(f"{name}\n{hashlib.sha256((root / name).read_bytes()).hexdigest()}\n".encode())
    return digest.hexdigest()


def source_root() -> Path:
    """The folder that holds ``lnhd_cli/`` (the repository in a development install): the
    sources a results file names are relative to it."""
    return Path(__file__).resolve().parents[2]


def source_digest(path: str) -> str:
    """The sha256 of one source file (a path relative to :func:`source_root`)."""
    from lnhd_cli.errors import WorkError

    full = source_root() / path
    if not full.is_file():
        raise WorkError(f"source {path} of a results file is missing ({full})")
    return hashlib.sha256(full.read_bytes()).hexdigest()


def canonical_options(options: dict) -> str:
    return json.dumps(options, sort_keys=True, separators=(", ", ": "))


@dataclass(frozen=True)
class Fingerprint:
    """The fingerprint of a results file and the parts it is made of (each a sha256)."""

    probe: dict[str, str]  # part of the probe (PROBES) the figures rest on -> its digest
    inputs: str  # "none" where the figures read no shipped file
    sources: dict[str, str]  # path -> digest
    options: str  # canonical JSON
    # the platform the probe ran on (:func:`platform`); not in ``value``: the same code has one
    # fingerprint, and where the platform differs only the simulated parts cannot be compared
    platform: str = ""

    @property
    def value(self) -> str:
        text = "\n".join([*(f"{k} {d}" for k, d in self.probe.items()), self.inputs,
                          *(f"{p} {d}" for p, d in self.sources.items()), self.options])
        return hashlib.sha256(text.encode()).hexdigest()

    def parts_line(self) -> str:
        sources = ", ".join(f"{p} {d[:12]}" for p, d in self.sources.items())
        probe = ", ".join(f"{k} {d[:12]}" for k, d in self.probe.items())
        return (f"<!-- fingerprint of: probe {probe}; inputs {self.inputs[:12]}; "
                f"sources {sources}; options {self.options}; platform {self.platform[:12]} -->")


def fingerprint(options: dict, sources: list[str], probes: tuple[str, ...] = tuple(PROBES),
                inputs: bool = True) -> Fingerprint:
    """The current code's fingerprint for figures chosen by ``options`` (plain JSON data),
    written by the modules ``sources`` (paths relative to :func:`source_root`), resting on the
    parts ``probes`` of the probe and, with ``inputs``, on the shipped files."""
    probes = tuple(sorted(probes))
    unknown = set(probes) - set(probe_parts())
    if unknown or not probes:
        raise ValueError(f"probes must be some of {', '.join(probe_parts())}, not {sorted(unknown)}")
    return Fingerprint({kind: probe(kind) for kind in probes}, inputs_digest() if inputs else "none",
                       {p: source_digest(p) for p in sources}, canonical_options(options),
                       platform())


# ----------------------------------------------------------------------------- writing
@dataclass(frozen=True)
class Block:
    """One named block of figures: Markdown lines (a table or a paragraph)."""

    id: str
    text: str
    machine: bool = False  # its figures depend on the machine (a wall time)


def results_text(name: str, command: str, blocks: list[Block], *, options: dict,
                 sources: list[str], title: str, intro: str = "",
                 probes: tuple[str, ...] = tuple(PROBES), inputs: bool = True) -> str:
    """A results file (the module doc's format) for figures ``command`` produced; the rest as
    :func:`fingerprint` takes it."""
    print_ = fingerprint(options, sources, probes, inputs)
    lines = [f"<!-- lnhd results: {name}; command: {command}; fingerprint: {print_.value} -->",
             print_.parts_line(), "", f"# {title}", "",
             f"Written by `{command}`. README.md and docs/ quote its blocks; {HOW} says how "
             "to remake and check them.", ""]
    if intro:
        lines += [intro, ""]
    for block in blocks:
        lines += [f"<!-- block: {block.id}{'; machine' if block.machine else ''} -->", "",
                  block.text.strip("\n"), "", BLOCK_END, ""]
    return "\n".join(lines)


def write_results(path: str | Path, name: str, command: str, blocks: list[Block], **more) -> None:
    """Write :func:`results_text` to ``path`` atomically."""
    from lnhd_cli.artifacts import atomic_write

    atomic_write(path, results_text(name, command, blocks, **more))


# ----------------------------------------------------------------------------- reading
@dataclass
class Results:
    """A results file read back: its header, what the fingerprint covered, its blocks."""

    name: str
    command: str
    fingerprint: str
    probe: dict[str, str]  # part of the probe -> digest prefix
    inputs: str
    sources: dict[str, str]  # path -> digest prefix
    options: dict
    blocks: dict[str, Block] = field(default_factory=dict)
    platform: str = ""  # digest prefix; "" in a file written before platforms were recorded


def _inner(lines: list[str]) -> str:
    """The lines between two markers, without the blank lines at either end."""
    text = "\n".join(lines).strip("\n")
    return "\n".join(line.rstrip() for line in text.split("\n"))


def read_results(text: str, file: str = "<results>") -> Results:
    """A results file's header and blocks; a malformed one is a WorkError naming the line."""
    from lnhd_cli.errors import WorkError

    lines = text.split("\n")
    head = HEADER.match(lines[0]) if lines else None
    parts = PARTS.match(lines[1]) if len(lines) > 1 else None
    if not head or not parts:
        raise WorkError(f"{file}:1: not a results file (no '<!-- lnhd results: ... -->' header "
                        "and fingerprint line)")
    sources = dict(item.rsplit(" ", 1) for item in parts["sources"].split(", ") if item)
    results = Results(head["name"], head["command"], head["fingerprint"],
                      dict(item.split(" ") for item in parts["probe"].split(", ")), parts["inputs"],
                      sources,
                      json.loads(parts["options"]), platform=parts["platform"] or "")
    opened, start = None, 0
    for number, line in enumerate(lines, 1):
        if (match := BLOCK.match(line)) is not None:
            if opened is not None:
                raise WorkError(f"{file}:{number}: block {match['id']} opens inside block {opened['id']}")
            opened, start = match, number
        elif line == BLOCK_END:
            if opened is None:
                raise WorkError(f"{file}:{number}: {BLOCK_END} without a block")
            results.blocks[opened["id"]] = Block(opened["id"], _inner(lines[start:number - 1]),
                                                 bool(opened["machine"]))
            opened = None
    if opened is not None:
        raise WorkError(f"{file}:{start}: block {opened['id']} is not closed")
    return results


def read_blocks(path: str | Path) -> dict[str, Block]:
    """The blocks of a results file, by id."""
    return read_results(Path(path).read_text(), str(path)).blocks


@dataclass(frozen=True)
class Region:
    """A marked region of a quoting file: a quote of a block, or unchecked figures."""

    kind: str  # quote | unchecked
    start: int  # line of the opening marker (1-based)
    end: int  # line of the closing marker
    text: str  # what stands between them (blank lines at the ends dropped)
    path: str = ""  # a quote's results file, relative to the repository
    id: str = ""  # ... and its block
    reason: str = ""  # an unchecked region's: machine, or history COMMIT


def regions(text: str, file: str = "<doc>") -> list[Region]:
    """Every quote and unchecked region of a Markdown file, in order (markers on lines of
    their own, not nested); a marker out of place is a WorkError naming its line."""
    from lnhd_cli.errors import WorkError

    found, opened, start = [], None, 0
    lines = text.split("\n")
    for number, line in enumerate(lines, 1):
        match = QUOTE.match(line) or UNCHECKED.match(line)
        if match is not None or line.startswith(("<!-- quote:", "<!-- unchecked:")):
            if match is None:
                raise WorkError(f"{file}:{number}: malformed marker: {line}")
            if opened is not None:
                raise WorkError(f"{file}:{number}: a marker inside the region of line {start}")
            opened, start = match, number
        elif line in (QUOTE_END, UNCHECKED_END):
            kind = "quote" if line == QUOTE_END else "unchecked"
            if opened is None or ("path" in opened.groupdict()) != (kind == "quote"):
                raise WorkError(f"{file}:{number}: {line} closes no {kind}")
            found.append(Region(kind, start, number, _inner(lines[start:number - 1]),
                                **({"path": opened["path"], "id": opened["id"]} if kind == "quote"
                                   else {"reason": opened["reason"]})))
            opened = None
    if opened is not None:
        raise WorkError(f"{file}:{start}: the region opened here is not closed")
    return found


# ----------------------------------------------------------------------------- checking
REFRESH = "python -m lnhd_cli.experiments.results refresh"


def other_platform(results: Results) -> bool:
    """Was ``results`` made on another platform than this machine's (:func:`platform`)? A file
    that records none was made before platforms were recorded: on this machine's, as far as
    anyone can tell."""
    return bool(results.platform) and not platform().startswith(results.platform)


def not_checked_here(results: Results) -> list[str]:
    """The parts of ``results``' fingerprint this machine cannot check bit for bit: the
    simulated ones where it was made on another platform."""
    return [kind for kind in results.probe if kind in SIMULATED] if other_platform(results) else []


def stale_parts(results: Results) -> list[str]:
    """What differs between the code that wrote ``results`` and the current code: empty when
    the fingerprint is the current code's (on another platform: each part it can check)."""
    unknown = set(results.probe) - set(probe_parts())
    if unknown:
        return [f"the probe's parts {', '.join(sorted(unknown))} (they no longer exist)"]
    skipped = set(not_checked_here(results))
    if skipped:  # the whole fingerprint cannot be recomputed here: its parts are the check
        probes = {kind: probe(kind) for kind in results.probe if kind not in skipped}
        inputs = inputs_digest() if results.inputs != "none" else "none"
        sources = {path: source_digest(path) for path in results.sources}
    else:
        now = fingerprint(results.options, list(results.sources), tuple(results.probe),
                          results.inputs != "none")
        if now.value == results.fingerprint:
            return []
        probes, inputs, sources = now.probe, now.inputs, now.sources
    differ = [f"the probe's {kind} ({PROBE_SAYS[kind]})" for kind, old in results.probe.items()
              if kind in probes and not probes[kind].startswith(old)]
    differ += ["the shipped inputs (rules/, data/, robots/, sweeps/)"] if not inputs.startswith(
        results.inputs) else []
    differ += [f"the source of {path}" for path, old in results.sources.items()
               if not sources[path].startswith(old)]
    if skipped:
        return differ
    return differ or ["the fingerprint (the header was edited)"]


def check_results_file(path: Path, shown: str) -> list[str]:
    """Problems of one committed results file: a fingerprint that is not the current code's."""
    results = read_results(path.read_text(), shown)
    differ = stale_parts(results)
    if not differ:
        return []
    # lnhd pipeline and lnhd sweep write OUT/results.md; the benchmarks write the file itself
    copy = (f" and copy the results.md it writes to {shown}"
            if results.command.startswith("lnhd ") else "")
    return [f"{shown}: its figures are not what the current code gives ({'; '.join(differ)} "
            f"changed): remake it with `{results.command}`{copy}, then run `{REFRESH}`"]


PLATFORM_FILE = f"{RESULTS_FOLDER}/platform.md"  # the platform the committed figures were made on


def reference_platform(root: Path) -> str | None:
    """The platform digest (prefix) the committed figures and logs were made on: the one
    ``docs/results/platform.md`` records; None where there is none."""
    path = root / PLATFORM_FILE
    if not path.is_file():
        return None
    return read_results(path.read_text(), PLATFORM_FILE).platform or None


def on_reference_platform(root: Path) -> bool:
    """Does this machine compute what the machine that made the committed figures computed
    (:func:`platform`)? Only then can a walk be checked bit for bit."""
    reference = reference_platform(root)
    return reference is None or platform().startswith(reference)


def platform_report() -> str:
    """The platform as people read it: the digest and what makes it (CPU, FMA, C library,
    versions)."""
    import platform as host

    import numpy

    flags = model = ""
    try:
        lines = Path("/proc/cpuinfo").read_text().splitlines()
        flags = next((line for line in lines if line.startswith(("flags", "Features"))), "")
        model = next((line.split(":", 1)[1].strip() for line in lines
                      if line.startswith("model name")), "")
    except OSError:
        pass
    fma = "yes" if " fma" in flags or " asimd" in flags else "no" if flags else "unknown"
    try:
        from importlib.metadata import version

        bullet = version("pybullet")
    except Exception:  # an unusual install: the digest still tells
        bullet = "unknown"
    libc = " ".join(host.libc_ver()) or "unknown"
    return "\n".join([
        f"| platform | {platform()[:12]} |", "| --- | --- |",
        f"| machine | {host.machine()} ({model or host.processor() or 'processor unknown'}) |",
        f"| FMA in the CPU | {fma} |", f"| C library | {libc} |",
        f"| Python | {host.python_version()} |", f"| numpy | {numpy.__version__} |",
        f"| PyBullet | {bullet} |"])


def platform_problems(root: Path) -> list[str]:
    """A committed results file made on another platform than ``docs/results/platform.md``
    records: figures of two machines mixed (walks differ from platform to platform)."""
    reference = reference_platform(root)
    if reference is None:
        return []
    problems = []
    for path in sorted((root / RESULTS_FOLDER).glob("*.md")):
        shown = path.relative_to(root).as_posix()
        made_on = read_results(path.read_text(), shown).platform
        if made_on and made_on != reference:
            problems.append(f"{shown}: made on platform {made_on}, the other figures on {reference} "
                            f"({PLATFORM_FILE}): remake it on their platform, or remake them all "
                            "on this one")
    return problems


def not_checked(root: Path) -> list[str]:
    """What the repository check could not check on this machine: per results file made on
    another platform, the simulated parts of its fingerprint."""
    notes = []
    for path in sorted((root / RESULTS_FOLDER).glob("*.md")):
        shown = path.relative_to(root).as_posix()
        results = read_results(path.read_text(), shown)
        parts = not_checked_here(results)
        if parts:
            notes.append(f"{shown}: made on platform {results.platform}, this machine's is "
                         f"{platform()[:12]}: its probe's {' and '.join(parts)} are not checked "
                         "bit for bit here (the start, the engine, the inputs and the sources are)")
    return notes


def check_quotes(text: str, shown: str, root: Path) -> list[str]:
    """Problems of one quoting file: a quote that is not its block verbatim, of a block or
    results file that does not exist."""
    problems = []
    for region in regions(text, shown):
        if region.kind != "quote":
            continue
        where = f"{shown}:{region.start}: quote of {region.path}#{region.id}"
        if not (root / region.path).is_file():
            problems.append(f"{where}: no such results file")
            continue
        block = read_blocks(root / region.path).get(region.id)
        if block is None:
            problems.append(f"{where}: no such block in {region.path}")
        elif block.text != region.text:
            problems.append(f"{where}: differs from the block (run `{REFRESH}`)")
    return problems


# a measured figure: millimetres, a percentage, a sagittal / frontal pair, a ratio (x0.10);
# a table of parameters (0.002, alpha 0.5, a formula) holds none of these
FIGURE = re.compile(r"\d ?mm\b|\d ?%|\d\.\d+ / [-+]?\d|\bx\d+\.\d")
UNIT = re.compile(r"\(mm\)|\bmm\b|%")  # a header that gives the unit of plain decimals below it
DECIMAL = re.compile(r"\d\.\d")


def unquoted_tables(text: str, file: str = "<doc>") -> list[tuple[int, str]]:
    """Markdown tables with measured figures (:data:`FIGURE`) outside every quote and
    unchecked region: (line, header row) each."""
    inside = set()
    for region in regions(text, file):
        inside.update(range(region.start, region.end + 1))
    tables, lines = [], text.split("\n")
    number = 0
    while number < len(lines):
        if lines[number].lstrip().startswith("|") and number + 1 not in inside:
            first = number
            while number < len(lines) and lines[number].lstrip().startswith("|"):
                number += 1
            body = lines[first + 2:number]
            if any(FIGURE.search(row) for row in body) or (
                    UNIT.search(lines[first]) and any(DECIMAL.search(row) for row in body)):
                tables.append((first + 1, lines[first].strip()))
        number += 1
    return tables


def quoting_files(root: Path) -> list[Path]:
    """The files whose figures are checked: README.md and docs/*.md."""
    return [root / "README.md", *sorted((root / "docs").glob("*.md"))]


def check_repository(root: Path) -> list[str]:
    """Every problem of the repository at ``root`` (what ``tests/test_results.py`` asserts is
    empty): each committed results file (``docs/results/*.md``) whose fingerprint is not the
    current code's, each quote in README.md and docs/*.md that is not its block verbatim or
    quotes a block that does not exist, and each table of measured figures there that stands
    in no quote and no unchecked region."""
    problems = platform_problems(root)
    for path in sorted((root / RESULTS_FOLDER).glob("*.md")):
        problems += check_results_file(path, path.relative_to(root).as_posix())
    for path in quoting_files(root):
        shown, text = path.relative_to(root).as_posix(), path.read_text()
        problems += check_quotes(text, shown, root)
        problems += [f"{shown}:{line}: a table of measured figures in no quote and no unchecked "
                     f"region: {header}" for line, header in unquoted_tables(text, shown)]
    return problems


def refresh(path: Path, root: Path) -> tuple[bool, list[str]]:
    """Copy into ``path`` every quoted block from its results file (those not made yet are left
    as they are); returns (changed, the results files not found)."""
    from lnhd_cli.artifacts import atomic_write
    from lnhd_cli.errors import WorkError

    text = path.read_text()
    lines, missing = text.split("\n"), []
    for region in reversed(regions(text, str(path))):
        if region.kind != "quote":
            continue
        if not (root / region.path).is_file():
            missing.append(region.path)
            continue
        block = read_blocks(root / region.path).get(region.id)
        if block is None:
            raise WorkError(f"{path}:{region.start}: no block {region.id} in {region.path}")
        lines[region.start:region.end - 1] = ["", *block.text.split("\n"), ""]
    new = "\n".join(lines)
    if new != text:
        atomic_write(path, new)
    return new != text, sorted(set(missing))


def compare(fresh: Results, committed: Results) -> list[str]:
    """The blocks whose figures differ between two results files of one command (machine
    blocks aside): what a rerun on a fresh clone should not show."""
    ids = dict.fromkeys([*committed.blocks, *fresh.blocks])
    return [i for i in ids if not (committed.blocks.get(i) or fresh.blocks.get(i)).machine
            and (committed.blocks.get(i) is None or fresh.blocks.get(i) is None
                 or committed.blocks[i].text != fresh.blocks[i].text)]


def main(argv: list[str] | None = None) -> int:
    """``python -m lnhd_cli.experiments.results refresh|check|compare|probe|platform ...`` (docs/cli.md,
    "Results files")."""
    import argparse

    from lnhd_cli.errors import LnhdError

    parser = argparse.ArgumentParser(prog="python -m lnhd_cli.experiments.results", description=__doc__.split("\n")[0])
    sub = parser.add_subparsers(dest="action", required=True)
    sub.add_parser("refresh", help="copy the blocks into the quotes (default: README.md and "
                   "docs/*.md)").add_argument("files", nargs="*")
    sub.add_parser("check", help="stale results files and quotes (default: the whole "
                   "repository, as the test suite checks it)").add_argument("files", nargs="*")
    pair = sub.add_parser("compare", help="the blocks that differ between two results files")
    pair.add_argument("fresh")
    pair.add_argument("committed")
    sub.add_parser("probe", help="print the probe's digests and the platform's as JSON (the same "
                   "on every machine of one platform, whatever BLAS kernel it picks)")
    sub.add_parser("platform", help="write the platform results file (docs/results/platform.md): "
                   "what the committed figures were made on").add_argument(
        "--results", default=PLATFORM_FILE, metavar="FILE")
    args = parser.parse_args(argv)
    try:
        return _act(args, Path.cwd())
    except LnhdError as error:
        print(f"error: {error}", file=sys.stderr)
        return error.exit_code


def _act(args, root: Path) -> int:
    if args.action == "probe":
        print(json.dumps({**{kind: probe(kind) for kind in probe_parts()}, "platform": platform()},
                         indent=2))
        return 0
    if args.action == "platform":
        write_results(args.results, "platform", "python -m lnhd_cli.experiments.results platform",
                      [Block("platform", platform_report(), machine=True)], options={},
                      sources=[], probes=("engine",), inputs=False,
                      title="The platform the figures were made on",
                      intro="Every results file records the platform digest of the machine that "
                      "made it (what the C library, numpy and PyBullet compute, nothing of lnhd's); "
                      "the committed ones were all made on this one. Walks are the same bit for "
                      "bit on every machine with this digest, whatever BLAS kernel it picks; on "
                      "another, the check compares what does not walk (docs/biped.md, \"Same "
                      "walks on every machine\").")
        print(f"{args.results}: platform {platform()[:12]}", file=sys.stderr)
        return 0
    if args.action == "compare":
        differ = compare(read_results(Path(args.fresh).read_text(), args.fresh),
                         read_results(Path(args.committed).read_text(), args.committed))
        for block in differ:
            print(f"block {block} differs", file=sys.stderr)
        return 1 if differ else 0
    if args.action == "check" and not args.files:
        problems = check_repository(root)
    else:
        problems = []
        for path in map(Path, args.files) if args.files else quoting_files(root):
            name = str(path.relative_to(root) if path.is_absolute() else path)
            if args.action == "refresh":
                changed, missing = refresh(path, root)
                print(f"{name}: {'refreshed' if changed else 'up to date'}"
                      + (f"; not made yet: {', '.join(missing)}" if missing else ""), file=sys.stderr)
            elif path.read_text().startswith("<!-- lnhd results:"):
                problems += check_results_file(path, name)
            else:
                problems += check_quotes(path.read_text(), name, root)
    for problem in problems:
        print(problem, file=sys.stderr)
    if args.action == "check" and not args.files:
        for note in not_checked(root):
            print(f"note: {note}", file=sys.stderr)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
