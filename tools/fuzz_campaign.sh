#!/usr/bin/env bash
# A fuzzing campaign over every cargo-fuzz target, for fuzz/RESULTS.md: each
# target fuzzed for SECONDS from its corpus (fuzz/corpus/<target>, grown in
# place; the file-fed targets also read the others' corpora as extra seeds),
# in JOBS parallel processes, and one Markdown table row per target printed
# from libFuzzer's final statistics: executions, exec/s, coverage (cov, ft),
# corpus size, new units, peak RSS, and the crash artifacts found.
#
#   tools/fuzz_campaign.sh SECONDS [SANITIZER [JOBS [TARGET...]]]
#
# SANITIZER: address (cargo fuzz's default) or none (the core has no unsafe
# code, #![forbid(unsafe_code)]; without ASan the same flights run 2-4 times
# faster; debug assertions and overflow checks stay on either way).
# Logs go to fuzz/logs/ (not kept in the repository).
set -euo pipefail
cd "$(dirname "$0")/../fuzz"
seconds="$1"; sanitizer="${2:-address}"; jobs="${3:-1}"; shift $(( $# < 3 ? $# : 3 ))
export RUSTC_BOOTSTRAP=1
target_dir="$PWD/target-$sanitizer"
cargo fuzz build -s "$sanitizer" --target-dir "$target_dir" 2>&1 | tail -1 >&2
targets=("$@"); [ ${#targets[@]} -gt 0 ] || mapfile -t targets < <(cargo fuzz list)
mkdir -p logs
file_fed=(load load_then_simulate budget tune payload)
# The statistics below are grepped from logs that may lack a line.
set +o pipefail
echo "| target | sanitizer | seconds | executions | exec/s | cov | ft | corpus | new units | peak RSS MB | crashes |"
echo "|---|---|---|---|---|---|---|---|---|---|---|"
for target in "${targets[@]}"; do
    mkdir -p "corpus/$target" "artifacts/$target"
    extra=()
    if [[ " ${file_fed[*]} " == *" $target "* ]]; then
        for other in "${file_fed[@]}"; do [ "$other" = "$target" ] || extra+=("corpus/$other"); done
    fi
    log="logs/$target-$sanitizer-$(date -u +%Y%m%dT%H%M%S).log"
    before=$(ls "artifacts/$target" | wc -l)
    parallel=(); [ "$jobs" -gt 1 ] && parallel=(-jobs="$jobs" -workers="$jobs")
    set +e
    cargo fuzz run -s "$sanitizer" --target-dir "$target_dir" "$target" "corpus/$target" "${extra[@]}" -- \
        -max_total_time="$seconds" -dict=ascent.dict -timeout=30 -rss_limit_mb=2048 \
        -print_final_stats=1 "${parallel[@]}" -artifact_prefix="artifacts/$target/" >"$log" 2>&1
    set -e
    # With -jobs, each worker logs to fuzz-N.log (which the controller's log
    # also echoes): the statistics are the workers' own, counted once.
    stats="$log"
    if [ "$jobs" -gt 1 ]; then
        stats="$log.workers"; cat fuzz-*.log >"$stats"; rm -f fuzz-*.log
    fi
    execs=$(grep -h 'stat::number_of_executed_units' "$stats" | awk '{s+=$2} END {print s+0}')
    rate=$(grep -h 'stat::average_exec_per_sec' "$stats" | awk '{s+=$2} END {print s+0}')
    rss=$(grep -h 'stat::peak_rss_mb' "$stats" | awk '{if ($2>m) m=$2} END {print m+0}')
    newu=$(grep -h 'stat::new_units_added' "$stats" | awk '{s+=$2} END {print s+0}')
    done_line=$({ grep -hE '^#[0-9]+[[:space:]]+DONE' "$stats" || true; } | tail -1)
    cov=$(sed -nE 's/.* cov: ([0-9]+) .*/\1/p' <<<"$done_line"); ft=$(sed -nE 's/.* ft: ([0-9]+) .*/\1/p' <<<"$done_line")
    corp=$(sed -nE 's/.* corp: ([0-9]+\/[0-9]+[KMG]?b) .*/\1/p' <<<"$done_line")
    crashes=$(( $(ls "artifacts/$target" | wc -l) - before ))
    echo "| \`$target\` | $sanitizer | $seconds | $execs | $rate | ${cov:-?} | ${ft:-?} | ${corp:-?} | $newu | $rss | $crashes |"
done
