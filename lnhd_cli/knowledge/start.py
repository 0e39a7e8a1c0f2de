"""The default LNHD start: the shipped expert rules fused with rules from the shipped logs.

Per rule base of the controller (the error map and the gait-phase rules, per
plane): the NFRB extracted (Wang-Mendel) from the demonstrator's DD log against
the expert's rule base, fused with it by the weighted mean (alpha 0.5). The
results are shipped in ``rules/start/`` (remade by ``python rules/make_start.py``,
the same steps as shell commands) and are what ``lnhd simulate`` and
``lnhd train`` use when given no rule bases.
"""

from __future__ import annotations

from dataclasses import dataclass

from lnhd_cli.artifacts import read_text
from lnhd_cli.errors import InputError
from lnhd_cli.fuzzy.rulebase import RuleBase, load_rule_base
from lnhd_cli.knowledge.extract import RuleExtractor
from lnhd_cli.knowledge.fuse import fuse
from lnhd_cli.knowledge.logs import read_log_in_frame
from lnhd_cli.shipped import shipped_path

DEMONSTRATION = "data/biped_demo_dd.csv"
# name in rules/start/ -> the expert's rule base it grows from
EXPERT_SOURCES = {
    "sagittal": "rules/sagittal_expert.yaml",
    "frontal": "rules/frontal_expert.yaml",
    "sagittal_phase": "rules/sagittal_phase_expert.yaml",
    "frontal_phase": "rules/frontal_phase_expert.yaml",
}
FUSION = {"op": "wavg", "alpha": 0.5}
SOURCES = ("expert", "data", "both")  # which knowledge a start is built from


# the balance channels and outputs in metres, by plane: what a start for another robot scales
SAGITTAL_METRES = ("X", "DX", "swing")
FRONTAL_METRES = ("Y", "DY", "sway")


def scaled_for_robot(rule_bases: list[RuleBase], robot) -> list[RuleBase]:
    """The rule bases with their ranges in metres scaled to ``robot``'s sole: sagittal ones by
    its length, frontal ones by its width, over the shipped biped's (unchanged for it)."""
    sx, sy = robot.scale
    if (sx, sy) == (1.0, 1.0):
        return list(rule_bases)
    factors = {**{n: sx for n in SAGITTAL_METRES}, **{n: sy for n in FRONTAL_METRES}}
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


def start_paths() -> list[str]:
    """The shipped default start, one file per rule base."""
    return [str(shipped_path(f"rules/start/{name}.yaml")) for name in EXPERT_SOURCES]


@dataclass
class StartPart:
    """One part of the start: the expert's rule base, its NFRB, the fused UFRB and both reports."""

    name: str
    expert: RuleBase
    nfrb: RuleBase
    ufrb: RuleBase
    extraction: dict
    fusion: dict


def build_start(expert_paths: dict[str, str] | None = None, demonstration: str | None = None,
                **fusion) -> list[StartPart]:
    """Extract and fuse every part of the start from the shipped (or given) files; ``fusion``
    is the operator ``op`` and its parameters (default :data:`FUSION`)."""
    expert_paths = expert_paths or {k: str(shipped_path(v)) for k, v in EXPERT_SOURCES.items()}
    log_path = demonstration or str(shipped_path(DEMONSTRATION))
    log_text = read_text(log_path)[0]
    parts = []
    for name, path in expert_paths.items():
        expert = load_rule_base(read_text(path)[0], path)
        log = read_log_in_frame(log_text, log_path, expert)
        extractor = RuleExtractor().fit(log, expert)
        fused, report = fuse_part(expert, extractor.rule_base_, **(fusion or FUSION))
        parts.append(StartPart(name, expert, extractor.rule_base_, fused, extractor.report_, report))
    return parts


def fuse_part(expert: RuleBase, nfrb: RuleBase, *, op: str, **params) -> tuple[RuleBase, dict]:
    """One part's UFRB: the expert's rules (first) fused with the NFRB (second) by ``op``
    with its parameters."""
    return fuse([expert, nfrb], ["expert", "data"], op=op, **params)


def start_rule_bases(parts: list[StartPart], sources: str, **fusion) -> list[RuleBase]:
    """A start from ``parts``: the experts' rules alone, the NFRBs alone, or both fused by
    ``fusion`` (the operator ``op`` and its parameters; default :data:`FUSION`)."""
    if sources == "expert":
        return [part.expert for part in parts]
    if sources == "data":
        return [part.nfrb for part in parts]
    if sources == "both":
        return [fuse_part(part.expert, part.nfrb, **(fusion or FUSION))[0] for part in parts]
    raise InputError(f"unknown sources '{sources}': use {', '.join(SOURCES)}")
