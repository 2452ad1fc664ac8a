#!/usr/bin/env bash
# The main job: set everything up, then run the paper's scenario (ODE plant, 400 Hz
# backstepping controller) and write its figures, log and summary to results/paper/.
# Idempotent.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-system-deps.sh
bash scripts/setup-python.sh
MPLBACKEND=Agg .venv/bin/surfctl run paper --out results/paper --force  # --force: a re-run replaces the results
echo "figures, summary.json and log.npz are in $PWD/results/paper/"
