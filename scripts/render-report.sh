#!/usr/bin/env bash
# Renders a run's report.html (and each of its SVG plots) to PNG with headless Chromium, and
# fails when Chromium reports an error or writes nothing.
#
#   scripts/render-report.sh RUN_DIR [OUT_DIR]
#
# Installs Debian's chromium package when it is missing (needs root and apt). PNGs go to
# OUT_DIR (default RUN_DIR/png): report.png and one <plot>.png per SVG.
set -euo pipefail
run=${1:?usage: scripts/render-report.sh RUN_DIR [OUT_DIR]}
out=${2:-$run/png}
run=$(cd "$run" && pwd)
[ -f "$run/report.html" ] || { echo "no report.html in $run" >&2; exit 2; }
browser=$(command -v chromium || command -v chromium-browser || command -v google-chrome || true)
if [ -z "$browser" ]; then
    echo "installing chromium (Debian package)…" >&2
    apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium >/dev/null
    browser=$(command -v chromium)
fi
mkdir -p "$out"
out=$(cd "$out" && pwd)
shot() { # shot URL PNG WIDTH HEIGHT
    local log
    log=$("$browser" --headless --no-sandbox --disable-gpu --hide-scrollbars --virtual-time-budget=2000 \
        --screenshot="$2" --window-size="$3,$4" "$1" 2>&1) || { echo "$log" >&2; exit 1; }
    if grep -E "ERROR:.*(Uncaught|Failed to load|net::ERR)" <<<"$log" >&2; then exit 1; fi
    [ -s "$2" ] || { echo "chromium wrote no $2" >&2; exit 1; }
    echo "$2"
}
shot "file://$run/report.html" "$out/report.png" 1000 4200
for svg in "$run"/*.svg; do
    [ -e "$svg" ] || continue
    w=$(grep -o 'width="[0-9]*"' "$svg" | head -1 | tr -dc 0-9)
    h=$(grep -o 'height="[0-9]*"' "$svg" | head -1 | tr -dc 0-9)
    shot "file://$svg" "$out/$(basename "${svg%.svg}").png" "${w:-900}" "${h:-400}"
done
