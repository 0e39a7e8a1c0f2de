#!/usr/bin/env bash
# Remake the experience logs, data/experience/SCENARIO_dd.csv (deterministic, byte for byte):
#   bash data/record_experience.sh            # every scenario that is not held out
#   bash data/record_experience.sh default    # one of them
# Experience is lnhd's own walks as data (issue 15): the expert's rules (error maps,
# gait-phase drafts, integral rules) trained with fuzzy feedback on the scenario for 25
# walks (--learn phase: the phase and integral rules learn, the error maps stay), and
# the kept rules' walk on that scenario, without exploration, written as a DD log by
# lnhd train --record-dd. No held-out scenario (robots/scenarios/heldout_*.yaml) is walked.
set -euo pipefail
cd "$(dirname "$0")/.."
SCENARIOS=(default payload push validation_gait validation_payload validation_push
           validation_slope dev_side dev_shove dev_brisk dev_heavy)
EXPERT=(rules/sagittal_expert.yaml rules/frontal_expert.yaml rules/sagittal_phase_expert.yaml
        rules/frontal_phase_expert.yaml rules/sagittal_integral_expert.yaml
        rules/frontal_integral_expert.yaml)
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
mkdir -p data/experience
for name in "${@:-${SCENARIOS[@]}}"; do
  case "$name" in heldout_*) echo "error: $name is held out" >&2; exit 2;; esac
  lnhd --quiet train --rules "${EXPERT[@]}" --scenario "robots/scenarios/$name.yaml" \
    --learn phase --trials 25 --seed 0 --out "$out/$name" \
    --record-dd "data/experience/${name}_dd.csv"
done
