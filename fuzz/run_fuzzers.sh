#!/bin/bash
# make fuzz: runs each fuzzer, one after the other, for SECONDS on its corpus
# fuzz/corpus/<target>/ (new interesting inputs are added there), then
# minimises the corpus with -merge=1 and prints what each run did.
#   fuzz/run_fuzzers.sh BUILD_DIR SECONDS TARGET...    (SECONDS = 0: only minimise)
# Inputs the fuzzer found are named by the SHA-1 of their content; those are
# the ones the merge minimises. Files with any other name (hand-made seeds,
# the inputs of fixed findings) are kept as they are, so a regression input
# never leaves the corpus for adding no new coverage. The corpus is checked
# in, so the merge keeps inputs for new edges only (not for new hit counts,
# -use_counters=0), smallest first, and at most FUZZ_CORPUS_BYTES (default
# 1000000, checkpoints 750000) of them per target: a state file is 60 kB, a
# checkpoint 70-140 kB, and the corpus of a long run would otherwise reach
# megabytes.
# A finding (crash, sanitizer report, timeout, out-of-memory) is written to
# BUILD_DIR/fuzz/artifacts/ and fails the script; the log is
# BUILD_DIR/fuzz/<target>.log. The scenario and data-file fuzzers stop at
# their first finding. The state-file and checkpoint fuzzers run in libFuzzer's fork mode
# and keeps going after one: HDF5 1.10.8 has bugs of its own on damaged
# files that fjord cannot prevent (fuzz/FINDINGS.md), and stopping at each
# would leave fjord's reader unfuzzed; every finding is still kept.
set -u
build=$1
seconds=$2
shift 2
here=$(cd "$(dirname "$0")" && pwd)
artifacts=$(cd "$build" && pwd)/fuzz/artifacts
mkdir -p "$artifacts"
status=0
summary=""
for t in "$@"; do
    exe=$build/fuzz/fuzz_$t
    corpus=$here/corpus/$t
    # The checkpoint corpus's named inputs (three real checkpoints as seeds,
    # the findings) already hold 0.7 MB: its fuzzer's inputs get less room.
    budget=${FUZZ_CORPUS_BYTES:-1000000}
    [ "$t" = checkpoint ] && budget=${FUZZ_CORPUS_BYTES:-750000}
    log=$build/fuzz/$t.log
    mkdir -p "$corpus"
    before=$(find "$corpus" -type f | wc -l)
    found_before=$(find "$artifacts" -name "$t-*" -type f | wc -l)
    args=(-max_total_time="$seconds" -rss_limit_mb=2048 -timeout=10 -print_final_stats=1
          -artifact_prefix="$artifacts/$t-")
    [ -f "$here/$t.dict" ] && args+=(-dict="$here/$t.dict")
    # Known leaks inside a library (fuzz/<target>.lsan.supp says which); the
    # slow unwinder lets an allocation's stack pass through libraries built
    # without frame pointers to the function a suppression names.
    lsan=""
    [ -f "$here/$t.lsan.supp" ] && lsan="suppressions=$here/$t.lsan.supp:print_suppressions=0:fast_unwind_on_malloc=0"
    asan=""
    if [ "$t" = state_file ] || [ "$t" = checkpoint ]; then  # checkpoints: HDF5 files too
        # HDF5 allocates what a damaged object header claims (petabytes)
        # before it checks it against the file; in a normal build malloc
        # returns null and HDF5 an error (read_state: "cannot be read"), so the
        # fuzzer's build must too, not stop at ASan's allocation-size-too-big.
        # fjord's own code then sees std::bad_alloc, which the target does not
        # catch: still a finding. (The replay test sets the same, fuzz/CMakeLists.txt.)
        asan="allocator_may_return_null=1"
        args+=(-fork=1 -ignore_crashes=1 -ignore_timeouts=1 -ignore_ooms=1)
    fi
    echo "== fuzz_$t: $seconds s on $corpus ($before inputs)"
    start=$(date +%s.%N)
    rc=0
    if [ "$seconds" -gt 0 ]; then
        ASAN_OPTIONS=$asan LSAN_OPTIONS=$lsan UBSAN_OPTIONS=print_stacktrace=1 "$exe" "${args[@]}" "$corpus" 2>&1 |
            tee "$log"
        rc=${PIPESTATUS[0]}
    else
        : >"$log"
    fi
    wall=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { printf "%.0f", b - a }')
    grown=$(find "$corpus" -type f | wc -l)
    found=$(( $(find "$artifacts" -name "$t-*" -type f | wc -l) - found_before ))
    if [ "$rc" = 0 ]; then
        merged=$(mktemp -d)
        if ASAN_OPTIONS=$asan LSAN_OPTIONS=$lsan "$exe" -merge=1 -use_counters=0 -rss_limit_mb=2048 -timeout=10 \
            "$merged" "$corpus" >"$log.merge" 2>&1; then
            find "$corpus" -type f -regextype posix-extended -regex '.*/[0-9a-f]{40}' -delete
            # The merge may keep a copy of a named file under its SHA-1: the named one stays.
            for f in "$corpus"/*; do rm -f "$merged/$(sha1sum <"$f" | cut -d' ' -f1)"; done
            kept=0
            for f in $(ls -Sr "$merged"); do  # smallest first
                size=$(stat -c %s "$merged/$f")
                [ $((kept + size)) -le "$budget" ] || break
                cp -n "$merged/$f" "$corpus/"
                kept=$((kept + size))
            done
        else
            echo "fuzz_$t: the merge failed (see $log.merge); corpus left unminimised"
            status=1
        fi
        rm -rf "$merged"
    fi
    [ "$rc" = 0 ] && [ "$found" = 0 ] || status=1
    after=$(find "$corpus" -type f | wc -l)
    execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
    rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
    if [ -z "$execs" ]; then  # fork mode prints no final stats: its last "#<executions>: ..." line
        execs=$(sed -n 's/^#\([0-9]*\): cov:.*/\1/p' "$log" | tail -1)
        [ -n "$execs" ] && [ "$wall" -gt 0 ] && rate=$((execs / wall))
    fi
    bytes=$(find "$corpus" -type f -printf '%s\n' | awk '{ s += $1 } END { print s + 0 }')
    summary+=$(printf '%-11s exit %s, %s s, %s executions (%s/s), %s findings, corpus %s -> %s inputs, %s bytes (%s before the merge)' \
        "$t" "$rc" "$wall" "${execs:-?}" "${rate:-?}" "$found" "$before" "$after" "$bytes" "$grown")$'\n'
done
echo "== fuzz summary"
printf '%s' "$summary"
[ "$status" = 0 ] || echo "findings are in $artifacts"
exit $status
