#!/usr/bin/env bash
# Fuzz every wire parser one at a time, one job each, for SECONDS (default 150) apiece, and
# print executions, corpus size and crashes per target. Needs a nightly toolchain and
# cargo-fuzz (`cargo install cargo-fuzz`). Not run in CI. From the repository root:
#   bash fuzz/run-all.sh 150
set -euo pipefail
seconds="${1:-150}"
target_dir="${CARGO_TARGET_DIR:-target}/fuzz"
cd "$(dirname "$0")/.."
cargo +nightly fuzz build -O -a --target-dir "$target_dir"
for target in localisation command wheels odometry envelope; do
    mkdir -p "fuzz/corpus/$target"
    log="$(mktemp)"
    status=0
    cargo +nightly fuzz run -O -a --target-dir "$target_dir" "$target" \
        "fuzz/corpus/$target" "fuzz/seeds/$target" -- \
        -max_total_time="$seconds" -dict=fuzz/wire.dict -print_final_stats=1 >"$log" 2>&1 || status=$?
    runs="$(grep -o 'stat::number_of_executed_units: [0-9]*' "$log" | grep -o '[0-9]*$' || true)"
    crashes="$(ls "fuzz/artifacts/$target" 2>/dev/null | wc -l)"
    echo "$target: exit $status, ${runs:-?} executions in ${seconds} s, corpus $(ls "fuzz/corpus/$target" | wc -l) inputs, artifacts $crashes"
    rm -f "$log"
done
