#!/usr/bin/env bash
# wivi's main job: system packages, then the paper's experiment end to end (`wivi run` on
# scenarios/three-months.toml): survey, training, the test day, every method, the report in
# runs/three-months-20240917/report/. A rerun keeps the finished stages.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup-system.sh
export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-/tmp}"
cargo build --release -p wivi
./target/release/wivi run "$@"
