#!/bin/sh
# fuzz_short.sh ANET CLANG WORKDIR: the libFuzzer targets for 20000 runs
# each with a fixed seed, the same inputs every time (tests/fuzz.sh; ANET
# and CLANG only name the tools' presence).
set -eu
here=$(cd "$(dirname "$0")" && pwd)
sh "$here/../fuzz.sh" "$here/../.." "$3" 20000
