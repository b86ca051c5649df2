#!/usr/bin/env bash
# Screenshots of a report page in headless Chromium (Debian's chromium package):
#   reports/screenshot.sh [DIR] [OUT_PREFIX]
# takes DIR/index.html (default reports/out) and writes OUT_PREFIX-top.png (the
# summary) and OUT_PREFIX-full.png (a long page), default reports/screenshots/report.
set -euo pipefail
dir=${1:-reports/out}
out=${2:-reports/screenshots/report}
chrome=$(command -v chromium || command -v chromium-browser || true)
[ -n "$chrome" ] || { echo "screenshot: no chromium (install Debian's chromium)" >&2; exit 2; }
[ -s "$dir/index.html" ] || { echo "screenshot: no $dir/index.html (run rayrobust report $dir)" >&2; exit 2; }
mkdir -p "$(dirname "$out")"
url="file://$(cd "$dir" && pwd)/index.html"
"$chrome" --headless --no-sandbox --disable-gpu --hide-scrollbars --window-size=1366,900 \
  --virtual-time-budget=10000 --screenshot="$out-top.png" "$url" >/dev/null 2>&1
"$chrome" --headless --no-sandbox --disable-gpu --hide-scrollbars --window-size=1366,5000 \
  --virtual-time-budget=10000 --screenshot="$out-full.png" "$url" >/dev/null 2>&1
echo "$out-top.png"
echo "$out-full.png"
