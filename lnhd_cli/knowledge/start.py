"""The default LNHD start: the shipped expert rules fused with rules from the shipped logs.

Six parts, per plane: the error map, the gait-phase rules and the integral rules
(docs/learning.md). Each grows from the expert's rule base (:data:`EXPERT_SOURCES`)
and the data that knows that part (:data:`DEFAULT_DATA`):

- the error maps from the **demonstrator** (``data/biped_demo_dd.csv``: a map of
  the error, walking the payload scenario), fused by the normalized weighted mean
  with alpha 0.5;
- the phase and integral rules from **experience** (``data/experience/*_dd.csv``:
  lnhd's own walks, the kept rules of 25 walks of learning on each scenario that is
  not held out, pooled), fused by the normalized weighted mean with alpha 0.25 (the
  robot's experience weighs three times the expert's untuned drafts).

Every NFRB is extracted by heuristic matching (:data:`EXTRACTION`) against the
expert's rule base, frontal rows in the support-foot frame. The results are shipped
in ``rules/start/`` (remade by ``python rules/make_start.py``, the same steps as the
shell commands docs/learning.md gives) and are what ``lnhd simulate`` and ``lnhd
train`` use when given no rule bases. :func:`start_rule_bases` gives the other starts
of the same parts (each source alone, the expert with one source).
"""

from __future__ import annotations

from dataclasses import dataclass

from pathlib import Path

from lnhd_cli.artifacts import read_text
from lnhd_cli.errors import InputError
from lnhd_cli.fuzzy.rulebase import RuleBase, load_rule_base
from lnhd_cli.knowledge.extract import RuleExtractor
from lnhd_cli.knowledge.fuse import fuse
from lnhd_cli.knowledge.logs import pooled, read_log_in_frame
from lnhd_cli.shipped import shipped_path

DEMONSTRATION = "data/biped_demo_dd.csv"
EXPERIENCE = "data/experience"  # every *_dd.csv in it, pooled
# name in rules/start/ -> the expert's rule base it grows from
EXPERT_SOURCES = {
    "sagittal": "rules/sagittal_expert.yaml",
    "frontal": "rules/frontal_expert.yaml",
    "sagittal_phase": "rules/sagittal_phase_expert.yaml",
    "frontal_phase": "rules/frontal_phase_expert.yaml",
    "sagittal_integral": "rules/sagittal_integral_expert.yaml",
    "frontal_integral": "rules/frontal_integral_expert.yaml",
}
# the data each part of the default start fuses with its expert's rules, and how
DEFAULT_DATA = {"sagittal": "demonstration", "frontal": "demonstration",
                "sagittal_phase": "experience", "frontal_phase": "experience",
                "sagittal_integral": "experience", "frontal_integral": "experience"}
FUSIONS = {"demonstration": {"op": "wavg", "alpha": 0.5},
           "experience": {"op": "wavg", "alpha": 0.25}}
FUSION = FUSIONS["demonstration"]  # a sweep's expert + data start without an operator of its own
EXTRACTION = {"method": "heuristic", "aggregate": "sum", "threshold": 0.5}
# which knowledge a start is built from: data = the demonstrator's, both = expert + demonstrator
SOURCES = ("expert", "data", "both", "experience", "expert+experience", "lnhd")


def experience_logs() -> list[str]:
    """The shipped experience logs, in name order."""
    return [str(p) for p in sorted(shipped_path(EXPERIENCE).glob("*_dd.csv"))]


def scaled_for_robot(rule_bases: list[RuleBase], robot) -> list[RuleBase]:
    """The rule bases with their ranges in metres scaled to ``robot``'s sole: sagittal ones by
    its length, frontal ones by its width, over the shipped biped's (unchanged for it). What
    is in metres the channel registry says (a channel registered with a unit of metres is
    scaled, :meth:`lnhd_cli.robot.channels.ChannelRegistry.lengths`)."""
    from lnhd_cli.robot.channels import CHANNELS

    sx, sy = robot.scale
    if (sx, sy) == (1.0, 1.0):
        return list(rule_bases)
    factors = {**{n: sx for n in CHANNELS.lengths("sagittal")},
               **{n: sy for n in CHANNELS.lengths("frontal")}}
    note = (f"Ranges in metres scaled for {robot.name}: x{sx:.4g} sagittal, x{sy:.4g} frontal "
            "(its sole over the shipped biped's).")
    return [base.scaled(factors, note) for base in rule_bases]


def scaled_evaluation(evaluation: RuleBase, robot) -> RuleBase:
    """The evaluation rule base (one input, the ZMP error's magnitude in m) scaled to
    ``robot``'s sole by the geometric mean of the two planes' factors."""
    sx, sy = robot.scale
    if (sx, sy) == (1.0, 1.0):
        return evaluation
    factor = (sx * sy) ** 0.5
    return evaluation.scaled({evaluation.input_names[0]: factor},
                             f"Ranges scaled for {robot.name}: x{factor:.4g}.")


# the robot the experience logs were walked on; any other robot starts without that experience
EXPERIENCED_ROBOT = "robots/urdf/biped.urdf"
START = "rules/start"  # the default start: the expert, the demonstrator and the experience
# for another robot: every part the expert's rules fused with the demonstrator's data
START_WITHOUT_EXPERIENCE = "rules/start_without_experience"


def start_paths(robot=None) -> list[str]:
    """The shipped start for ``robot`` (a :class:`~lnhd_cli.robot.biped.Robot`; default: the
    shipped biped), one file per rule base: ``rules/start/`` for the robot the experience logs
    were walked on, ``rules/start_without_experience/`` for any other
    (docs/biped.md, "A start for another robot")."""
    folder = START if robot is None or has_experience(robot.urdf) else START_WITHOUT_EXPERIENCE
    return [str(shipped_path(f"{folder}/{name}.yaml")) for name in EXPERT_SOURCES]


def start_for(robot) -> tuple[list[RuleBase], list[str]]:
    """The shipped start for ``robot`` (:func:`start_paths`), loaded and scaled to its sole
    (:func:`scaled_for_robot`), and its files: what ``lnhd simulate`` and ``lnhd train`` walk
    when given no rule bases."""
    paths = start_paths(robot)
    bases = [load_rule_base(read_text(path)[0], path) for path in paths]
    return scaled_for_robot(bases, robot), paths


def has_experience(urdf: str) -> bool:
    """Was the shipped experience walked on the robot of ``urdf`` (a path)? It is the shipped
    biped's, byte for byte (a copy made by ``lnhd examples`` included)."""
    try:
        return Path(urdf).read_bytes() == shipped_path(EXPERIENCED_ROBOT).read_bytes()
    except OSError:
        return False


@dataclass
class StartPart:
    """One part of the start: the expert's rule base, the NFRB of each data source, the
    fused UFRB of the default start and the reports."""

    name: str
    expert: RuleBase
    nfrb: RuleBase  # from the demonstrator's log
    experience: RuleBase  # from the experience logs
    ufrb: RuleBase  # the default start's: the expert fused with DEFAULT_DATA[name]
    extraction: dict  # the demonstrator's extraction report
    experience_extraction: dict
    fusion: dict  # the default start's fusion report

    def data(self, source: str) -> RuleBase:
        """The NFRB of ``source`` (``demonstration`` or ``experience``)."""
        return self.nfrb if source == "demonstration" else self.experience


def _extracted(texts: list[tuple[str, str]], expert: RuleBase) -> RuleExtractor:
    logs = [read_log_in_frame(text, file, expert) for text, file in texts]
    return RuleExtractor(**EXTRACTION).fit(pooled(logs), expert)


def build_start(expert_paths: dict[str, str] | None = None, demonstration: str | None = None,
                experience: list[str] | None = None, **fusion) -> list[StartPart]:
    """Extract and fuse every part of the start from the shipped (or given) files.
    ``fusion``: the operator ``op`` and its parameters for every part (default: per data
    source, :data:`FUSIONS`)."""
    expert_paths = expert_paths or {k: str(shipped_path(v)) for k, v in EXPERT_SOURCES.items()}
    demo = [read_text(demonstration or str(shipped_path(DEMONSTRATION)))]
    lived = [read_text(path) for path in (experience or experience_logs())]
    parts = []
    for name, path in expert_paths.items():
        expert = load_rule_base(read_text(path)[0], path)
        nfrb, learned = _extracted(demo, expert), _extracted(lived, expert)
        source = DEFAULT_DATA.get(name, "demonstration")
        data = nfrb if source == "demonstration" else learned
        fused, report = fuse_part(expert, data.rule_base_, source, **(fusion or FUSIONS[source]))
        parts.append(StartPart(name, expert, nfrb.rule_base_, learned.rule_base_, fused,
                               nfrb.report_, learned.report_, report))
    return parts


def fuse_part(expert: RuleBase, nfrb: RuleBase, source: str = "data", *, op: str,
              **params) -> tuple[RuleBase, dict]:
    """One part's UFRB: the expert's rules (first) fused with an NFRB (second, labelled
    ``source``) by ``op`` with its parameters, the sources normalized."""
    return fuse([expert, nfrb], ["expert", source], op=op, **params)


def start_rule_bases(parts: list[StartPart], sources: str, **fusion) -> list[RuleBase]:
    """A start from ``parts``: the experts' rules alone (``expert``), an NFRB alone
    (``data``: the demonstrator's; ``experience``), the expert fused with one of them
    (``both``: with the demonstrator's; ``expert+experience``) by ``fusion`` (the operator
    ``op`` and its parameters; default: that source's in :data:`FUSIONS`), or the default
    start (``lnhd``)."""
    if sources == "expert":
        return [part.expert for part in parts]
    if sources == "data":
        return [part.nfrb for part in parts]
    if sources == "experience":
        return [part.experience for part in parts]
    if sources == "lnhd":
        return [part.ufrb for part in parts]
    if sources in ("both", "expert+experience"):
        source = "demonstration" if sources == "both" else "experience"
        return [fuse_part(part.expert, part.data(source), source,
                          **(fusion or FUSIONS[source]))[0] for part in parts]
    raise InputError(f"unknown sources '{sources}': use {', '.join(SOURCES)}")
