#!/usr/bin/env bash
# Remake the sensor logs recorded from the PyBullet biped (deterministic):
#   bash data/record.sh
# The demonstrator (--controller demo) walks the payload scenario; its ticks are
# written as DD (X, DX, swing, Y, DY, sway, phase, foot) and ID (X, swing, X_next, ...,
# phase, foot) logs.
set -euo pipefail
cd "$(dirname "$0")/.."
out=$(mktemp -d)
lnhd --quiet simulate --controller demo --scenario robots/scenarios/payload.yaml --seed 0 \
  --out "$out/payload" --record-dd data/biped_demo_dd.csv --record-id data/biped_demo_id.csv
lnhd --quiet simulate --controller demo --scenario robots/scenarios/default.yaml --seed 1 \
  --out "$out/default" --record-dd data/biped_demo_default_dd.csv
rm -r "$out"
