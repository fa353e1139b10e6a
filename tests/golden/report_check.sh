#!/bin/sh
# report_check.sh ANET WORKDIR: the HTML report of a failing --compare-to,
# opened in headless Chromium (Debian's `chromium`): the page loads, every
# image in it decodes, and the failing image is listed first although the
# scene names it last.
set -u
anet=$1; work=$2
here=$(cd "$(dirname "$0")" && pwd)
browser=$(command -v chromium || command -v chromium-browser || true)
if [ -z "$browser" ]; then
    echo "report_check.sh: chromium is not installed (scripts/install-deps.sh --test installs it)" >&2
    exit 1
fi
rm -rf "$work"
# network.png (the scene's last image) drawn with another range: it alone differs
"$anet" run "$here/golden.scene" -o "$work" --quiet --compare-to "$here/expected" \
    --set 'outputs.heatmap.[1].range=0.3' > "$work.log" 2>&1
code=$?
cat "$work.log"
if [ "$code" != 1 ]; then
    echo "report_check.sh: anet run exited $code, expected 1 (one image differs)" >&2
    exit 1
fi
report="$work/compare-report/index.html"
[ -f "$report" ] || { echo "report_check.sh: no $report" >&2; exit 1; }
# a profile of its own, so nothing of the machine's is read or written
"$browser" --headless --no-sandbox --disable-gpu --no-first-run --user-data-dir="$work/profile" \
    --virtual-time-budget=10000 --dump-dom "file://$report" > "$work/dom.html" 2> "$work/chromium.log"
images=$(sed -n 's/.*<body[^>]*data-images="\([0-9]*\)".*/\1/p' "$work/dom.html")
decoded=$(sed -n 's/.*<body[^>]*data-decoded="\([0-9]*\)".*/\1/p' "$work/dom.html")
first=$(grep -o '<section class="row [a-z]*" data-name="[^"]*"' "$work/dom.html" | head -n 1)
echo "report: $images images, $decoded decoded; first row: $first"
if [ -z "$images" ] || [ "$images" -lt 12 ] || [ "$decoded" != "$images" ]; then
    echo "report_check.sh: not every image decoded (chromium log: $work/chromium.log)" >&2
    exit 1
fi
case "$first" in
    *'class="row fail" data-name="network.png"'*) ;;
    *) echo "report_check.sh: the failing image is not listed first" >&2; exit 1 ;;
esac
echo "report_check.sh: ok"
