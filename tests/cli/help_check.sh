#!/bin/sh
# help_check.sh ANET SRC: `anet help` lists every option of every command,
# and each command's own help explains every option its parser takes.
# The options are read from the parsers' sources (every "--name" literal
# in SRC/cli/*.c), so an option added without its help fails here.
# A study command (accuracy, limits, sweep) refuses the options of a run;
# render refuses --compare-to, --resume and --restart: those are checked
# to be refused, not explained.
set -u
anet=$1; src=$2
fail() { echo "help_check.sh: $*" >&2; exit 1; }
options() { grep -oh '"--[a-z][-a-z]*"' "$@" | tr -d '"' | sort -u; }
has() { printf '%s\n' "$1" | grep -q -e "$2\([^-a-z]\|\$\)"; }

general=$("$anet" help) || fail "anet help failed"
n=0
for o in $(options "$src"/cli/*.c); do
    has "$general" "$o" || fail "anet help does not list $o"
    n=$((n + 1))
done
[ $n -ge 30 ] || fail "only $n options found in $src/cli: wrong SRC?"
echo "anet help lists all $n options"

for c in accuracy bench compare limits render sweep; do
    text=$("$anet" help $c) || fail "anet help $c failed"
    for o in $(options "$src/cli/cmd_$c.c"); do
        case "$c $o" in "render --compare-to" | "render --resume" | "render --restart") continue ;; esac
        has "$text" "$o" || fail "anet help $c does not explain $o"
    done
done
run=$("$anet" help run)
compare=$("$anet" help compare)
for o in $(options "$src/cli/common.c"); do # the run's options: anet help run
    case $o in --help | --version) continue ;; esac
    # the tolerances are explained once, by anet help compare, which run's help names
    if has "$compare" "$o" && printf '%s\n' "$run" | grep -q 'tolerances.*anet help compare'; then
        continue
    fi
    has "$run" "$o" || fail "anet help run does not explain $o"
done
echo "each command's help explains its options"

err=${TMPDIR:-/tmp}/help_check.$$
for c in accuracy limits sweep; do
    for o in "--compare-to x" "--gl egl" --deterministic --restart "--resume x"; do
        # shellcheck disable=SC2086 # the option and its value, split
        "$anet" $c $o > /dev/null 2> "$err"
        rc=$?
        grep -q "$c takes no ${o%% *}: it is an option of .anet run." "$err" && [ $rc = 2 ] ||
            fail "$c $o: exit $rc, $(cat "$err")"
    done
done
rm -f "$err"
echo "the study commands refuse a run's options"
echo "help_check.sh: all checks passed"
