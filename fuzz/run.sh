#!/usr/bin/env bash
# Runs wivi's cargo-fuzz targets for a set time each, from a seed corpus made of the
# repository's fixtures, and prints each target's executions, rate and crashes.
#
#   fuzz/run.sh [SECONDS] [TARGET...]     (default: 300 s each; scene scenario dataset model)
#
# Needs a nightly toolchain and cargo-fuzz (`cargo install cargo-fuzz`). Built without a
# sanitizer (`-s none`): the code under test is safe Rust, and what is sought is a panic,
# which libFuzzer reports as a crash either way. Crashing inputs land in
# fuzz/artifacts/TARGET/; reproduce one with `cargo +nightly fuzz run -s none TARGET FILE`.
# The same targets run, bounded, under `cargo test` (sim/tests/fuzz_readers.rs,
# localizer/tests/fuzz_readers.rs).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-300}
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(scene scenario dataset model)

# The seed corpus: every scene and scenario in the repository and its tests, and the seed
# dataset and model (written by localizer/tests/fuzz_readers.rs from the synthetic test
# datasets), one file per input.
seed() {
    local target=$1
    local dir=fuzz/corpus/$target
    mkdir -p "$dir"
    case $target in
    scene)
        cp scenes/*.toml sim/tests/fixtures/*.toml sim/tests/fixtures/scenes/*.toml \
            tools/tests/fixtures/*.toml "$dir"/ ;;
    scenario)
        cp scenarios/*.toml "$dir"/ ;;
    dataset)
        # The first byte picks the file the rest replaces (fuzz/shared/localizer_targets.rs).
        local i=0
        for f in manifest.json records.json rssi/000000.i16 images/000000.png; do
            { printf "\\x0$i"; cat "fuzz/seeds/dataset/$f"; } > "$dir/seed-$i"
            i=$((i + 1))
        done ;;
    model)
        cp fuzz/seeds/model/model.json "$dir"/ ;;
    esac
}

cargo +nightly fuzz build -s none
mkdir -p fuzz/logs
for t in "${targets[@]}"; do
    seed "$t"
    log=fuzz/logs/$t.log
    # Scenes up to 16 kB: the checks are the same for a small floor as for the 62 kB teaching
    # building, which the TOML parser alone would hold to a quarter of the rate
    # (docs/reliability.md).
    max_len=131072
    [ "$t" = scene ] && max_len=16384
    echo "== $t: ${seconds} s"
    status=0
    cargo +nightly fuzz run -s none "$t" "fuzz/corpus/$t" -- \
        -max_total_time="$seconds" -print_final_stats=1 -max_len="$max_len" \
        -timeout=10 -rss_limit_mb=4096 >"$log" 2>&1 || status=$?
    execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo "?")
    rate=$(grep -o 'stat::average_exec_per_sec: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo "?")
    crashes=$(ls "fuzz/artifacts/$t" 2>/dev/null | wc -l)
    echo "$t: $execs executions in ${seconds} s ($rate exec/s), exit $status, $crashes crash files in fuzz/artifacts/$t"
done
