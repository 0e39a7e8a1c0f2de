"""Knowledge: sensor logs, rule extraction (NFRB), inversion (IR -> DR), fusion (UFRB) and
rule-by-rule comparison (``lnhd diff``)."""

from lnhd_cli.knowledge.logs import Log, read_log, read_log_in_frame
from lnhd_cli.knowledge.extract import RuleExtractor, extract_log
from lnhd_cli.knowledge.infer import InferredTable, infer_table
from lnhd_cli.knowledge.invert import invert
from lnhd_cli.knowledge.fusion_operators import (OPERATORS, FusionOperator, Parameter, declared_parameters,
                                       get_operator)
from lnhd_cli.knowledge.fuse import check_fusion, fuse, source_labels
from lnhd_cli.knowledge.diff import diff_markdown, diff_rule_bases

__all__ = [
    "FusionOperator", "InferredTable", "Log", "OPERATORS", "Parameter", "RuleExtractor",
    "check_fusion", "declared_parameters", "diff_markdown", "diff_rule_bases", "extract_log",
    "fuse", "get_operator", "infer_table", "invert", "read_log", "read_log_in_frame",
    "source_labels",
]
