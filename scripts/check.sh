#!/usr/bin/env bash
# wivi's static checks, run by CI before the tests: formatting, clippy with warnings as
# errors (the lint table is the workspace's, [workspace.lints] in Cargo.toml), the API docs
# without a broken link, no cycle between the modules of a crate, and a simulator that
# does not compile the networks (wivi-sim depends on wivi-dataset, not on wivi-localizer).
set -euo pipefail
cd "$(dirname "$0")/.."
cargo fmt --all --check
cargo clippy --workspace --all-targets -- -D warnings
RUSTDOCFLAGS="-D warnings" cargo doc --no-deps --workspace
/usr/bin/python3 scripts/module-cycles.py --self-test
if cargo tree -p wivi-sim -e normal,build --prefix none | grep -E '^(candle-|wivi-localizer|tokenizers|zip) '; then
    echo "check: wivi-sim depends on the crates above; the simulator must not compile the networks" >&2
    exit 1
fi
echo "check: formatting, clippy, docs, module cycles and wivi-sim's dependencies are clean"
