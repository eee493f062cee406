#!/usr/bin/env bash
# The nightly page as a person sees it: rsim nightly on a private workspace (one scripted skill,
# a short recorded suite and one never recorded), then Debian's chromium, headless, parses the
# page (its DOM after parsing is checked for the header, one row per suite run with a verdict
# badge, a drill-down per suite and a trend chart with its band) and takes a screenshot.
#   nightly_page_browser_test.sh RSIM SOURCE_DIR [SCREENSHOT_COPY.png]
# With a third argument the screenshot is also copied there (docs/nightly_page.png is made so).
set -euo pipefail
rsim=$1
source_dir=$2
copy_to=${3:-}
chromium=$(command -v chromium || true)
if [ -z "$chromium" ]; then
  echo "nightly_page_browser_test: chromium not found; scripts/setup.sh installs it (apt: chromium)" >&2
  exit 1
fi

work=$(mktemp -d "${TMPDIR:-/tmp}/rsim_nightly_page.XXXXXX")
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/rskills" "$work/eval/suites"
ln -s "$source_dir/embodiments" "$work/embodiments"
cp -r "$source_dir/rskills/scripted-aloha-transfer-cube" "$work/rskills/transfer"
rm -rf "$work/rskills/transfer/eval"
sed -i '/^benchmarks:/,$d' "$work/rskills/transfer/rskill.yaml"
echo "benchmarks: {}" >> "$work/rskills/transfer/rskill.yaml"
cat > "$work/eval/suites/rsim_page_transfer.yaml" <<'EOF'
id: rsim_page_transfer
description: Short transfer-cube suite for the page test (recorded).
embodiment: aloha
tasks: [transfer_cube]
episodes: 3
base_seed: 2000
EOF
cat > "$work/eval/suites/rsim_page_unrecorded.yaml" <<'EOF'
id: rsim_page_unrecorded
description: Short transfer-cube suite for the page test (no record).
embodiment: aloha
tasks: [transfer_cube]
episodes: 2
base_seed: 3000
EOF
export RSIM_ROOT="$work"
"$rsim" eval --skill transfer --suite rsim_page_transfer --jobs 2 --record > "$work/record.log" 2>&1
# Two nights: the second page's trend chart has two points and a band.
"$rsim" nightly --out "$work/results/nightly/2026-01-01" --jobs 2 --no-videos > /dev/null 2>&1
"$rsim" nightly --out "$work/results/nightly/2026-01-02" --jobs 2 --no-videos \
  > "$work/nightly.log" 2>&1
page="$work/results/nightly/2026-01-02/index.html"

browse() {
  timeout 90 "$chromium" --headless --no-sandbox --disable-gpu --disable-dev-shm-usage \
    --no-first-run --user-data-dir="$work/profile" "$@" 2> "$work/chromium.log"
}
browse --dump-dom "file://$page" > "$work/dom.html"
browse --window-size=1280,1400 --screenshot="$work/page.png" "file://$page" > /dev/null

failures=0
expect() {  # expect COUNT PATTERN WHAT: the parsed DOM holds PATTERN exactly COUNT times
  local got
  got=$( (grep -o -- "$2" "$work/dom.html" || true) | wc -l)
  if [ "$got" != "$1" ]; then
    echo "FAIL: $3: expected $1 of '$2' in the parsed page, found $got" >&2
    failures=$((failures + 1))
  fi
}
expect 1 '<h1>rsim nightly 20[0-9-]*</h1>' "a header naming the date"
expect 1 '<dt>revision</dt>' "the revision"
expect 1 '<dt>machine</dt>' "the machine"
expect 1 '<dt>renderer</dt><dd>[^<][^<]*</dd>' "the renderer"
expect 1 '<table id="runs">' "the runs table"
expect 2 '<tr class="run"' "one row per suite run"
expect 1 '<span class="badge pass">pass</span></td>' "the recorded suite's pass badge"
expect 1 '<span class="badge none">no baseline</span></td>' "the unrecorded suite's badge"
expect 2 '<section class="suite"' "a drill-down per suite"
expect 2 '<table class="outcomes">' "an outcome table per suite"
expect 2 '<table class="latency">' "latency percentiles per suite"
expect 2 '<svg class="trend"' "a trend chart per suite"
expect 2 '<polygon class="band"' "interval bands"
expect 0 '<script' "no script"
if [ ! -s "$work/page.png" ] || [ "$(stat -c %s "$work/page.png")" -lt 20000 ]; then
  echo "FAIL: no screenshot, or an empty one ($(stat -c %s "$work/page.png" 2>/dev/null || echo 0) bytes)" >&2
  cat "$work/chromium.log" >&2
  failures=$((failures + 1))
fi
if [ "$failures" -gt 0 ]; then
  echo "nightly log:" >&2
  cat "$work/nightly.log" >&2
  exit 1
fi
[ -n "$copy_to" ] && cp "$work/page.png" "$copy_to"
echo "nightly_page_browser_test: the page parses in chromium with its structure; screenshot $(stat -c %s "$work/page.png") bytes"
