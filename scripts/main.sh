#!/usr/bin/env bash
# The main job: set everything up, then run it. Idempotent.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-system-deps.sh
bash scripts/setup-python.sh
.venv/bin/surfctl model pa10
