#!/usr/bin/env bash
# A short fuzz run of every cargo-fuzz target, so that the harness cannot rot:
# each target is built instrumented and fuzzed for a few seconds from its seed
# corpus (copied to a scratch directory, so the repository's corpus is not
# grown). Any crash, panic, timeout or out-of-memory fails the run.
#
#   tools/fuzz_smoke.sh [SECONDS_PER_TARGET]     (default 6; 8 targets)
#
# cargo-fuzz needs nightly's -Z flags; RUSTC_BOOTSTRAP=1 lets the stable
# toolchain accept them (see fuzz/RESULTS.md). cargo-fuzz itself is installed
# from crates.io when missing.
set -euo pipefail
cd "$(dirname "$0")/../fuzz"
seconds="${1:-6}"
export RUSTC_BOOTSTRAP=1
if ! cargo fuzz --version >/dev/null 2>&1; then
    cargo install cargo-fuzz --locked --version 0.13.2 --quiet
fi
cargo fuzz build 2>&1 | tail -1
scratch="$(mktemp -d)"
trap 'rm -rf "$scratch"' EXIT
for target in $(cargo fuzz list); do
    mkdir -p "$scratch/$target" "$scratch/artifacts-$target"
    cp corpus/"$target"/seed-* "$scratch/$target/"
    if ! cargo fuzz run "$target" "$scratch/$target" -- \
        -max_total_time="$seconds" -dict=ascent.dict -timeout=20 -rss_limit_mb=2048 \
        -artifact_prefix="$scratch/artifacts-$target/" >"$scratch/$target.log" 2>&1; then
        tail -40 "$scratch/$target.log"
        echo "fuzz smoke: $target FAILED (artifacts: $(ls "$scratch/artifacts-$target"))" >&2
        exit 1
    fi
    echo "fuzz smoke: $target ok: $({ grep -E '^#[0-9]+[[:space:]]+DONE' "$scratch/$target.log" || true; } | tail -1)"
done
