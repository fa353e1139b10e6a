#!/bin/sh
# fuzz.sh SRC BUILD LIMIT: builds the libFuzzer targets (the scene parser,
# the PNG reader, the checkpoint reader) with clang (the
# library instrumented for coverage, ASan and UBSan) into BUILD and runs
# each on a copy of its seed corpus (tests/fuzz/corpus_*; what it finds new
# stays in BUILD). LIMIT is a number of runs with a fixed seed (the same
# inputs every time: the test `fuzz_short` of the normal suite gives 20000),
# or SECONDS followed by "s" for a run of that long with a random seed
# (docs/reliability.md). Any crash, leak or undefined behaviour fails, and
# the input that caused it is saved in BUILD (crash-*, leak-*): add it to
# tests/fuzz/regressions and to a test. ANET_OSMESA in the environment
# (default AUTO) is the CMake option of that name (the test passes its own
# build's).
set -eu
src=$1; build=$2; limit=$3
# (the checkpoint target resumes a run for each input it accepts, a
# hundred times slower than the parsers: it gets a fifth of the runs)
runs_of() {
    case $limit in
    *s) echo "-max_total_time=${limit%s}" ;;
    *) [ "$1" = ckpt ] && echo "-runs=$((limit / 5)) -seed=1" || echo "-runs=$limit -seed=1" ;;
    esac
}
flags="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -g"
CC=clang cmake -S "$src" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DANET_FUZZ=ON \
    -DBUILD_TESTING=OFF -DANET_OSMESA="${ANET_OSMESA:-AUTO}" -DCMAKE_C_FLAGS="$flags" \
    -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" > /dev/null
cmake --build "$build" -j2 --target fuzz_scene fuzz_png fuzz_ckpt > "$build.log" 2>&1 || { tail -n 30 "$build.log"; exit 1; }
export LSAN_OPTIONS=suppressions=$src/tests/lsan.supp:print_suppressions=0
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
for t in scene png ckpt; do
    corpus=$build/corpus_$t
    mkdir -p "$corpus"
    cp "$src"/tests/fuzz/corpus_$t/* "$corpus"/
    # the checkpoint target writes a true checkpoint of its scene as a seed
    export ANET_FUZZ_CKPT_SEED="$build/corpus_ckpt"
    (cd "$build" && ./fuzz_$t $(runs_of $t) -max_len=65536 -print_final_stats=1 \
        "$corpus" > "fuzz_$t.log" 2>&1) || { tail -n 40 "$build/fuzz_$t.log"; exit 1; }
    grep -E 'stat::number_of_executed_units|cov:' "$build/fuzz_$t.log" | tail -n 2
done
