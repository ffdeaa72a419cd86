#!/usr/bin/env bash
# wivi's test command: system packages, then every test of the workspace in release mode
# (tests render and train; unoptimized they crawl).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup-system.sh
bash scripts/setup-python.sh
export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-/tmp}"
cargo test --release --workspace "$@"
