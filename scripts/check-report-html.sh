#!/usr/bin/env bash
# Opens an SDU HTML report (sdu-report) in headless Chromium and checks the
# rendered DOM.
#
#   scripts/check-report-html.sh REPORT.html [SECTION-ID ...]
#
# Checks that Chromium loads the file and dumps a DOM, that the DOM has an
# element with id="SECTION-ID" for every id given, and that it has at least
# one <svg> element when the report file contains figures (<figure> with an
# inline <svg>). Network access is blocked for the browser: a self-contained
# report renders without it.
#
# Environment: CHROMIUM (default: chromium, then chromium-browser on PATH),
# CHECK_TIMEOUT_S (default 60).
#
# Exit status: 0 all checks passed, 1 a check failed, 2 usage error or
# Chromium missing or failed to run.
set -euo pipefail

usage() {
    echo "usage: $0 REPORT.html [SECTION-ID ...]" >&2
    exit 2
}

[[ $# -ge 1 ]] || usage
report=$1
shift

if [[ ! -f $report ]]; then
    echo "check-report-html: no such file: $report" >&2
    exit 2
fi

chromium=${CHROMIUM:-}
if [[ -z $chromium ]]; then
    for candidate in chromium chromium-browser; do
        if command -v "$candidate" >/dev/null 2>&1; then
            chromium=$(command -v "$candidate")
            break
        fi
    done
fi
if [[ -z $chromium ]] || ! command -v "$chromium" >/dev/null 2>&1; then
    echo "check-report-html: Chromium not found (looked for chromium, chromium-browser; set CHROMIUM=...)." >&2
    echo "check-report-html: on Debian: apt-get install -y chromium" >&2
    exit 2
fi

abs=$(realpath -- "$report")
# Percent-encode the characters that would change the meaning of a file URL.
url_path=${abs//%/%25}
url_path=${url_path// /%20}
url_path=${url_path//#/%23}
url_path=${url_path//\?/%3F}
url="file://$url_path"

work=$(mktemp -d)
trap 'rm -rf -- "$work"' EXIT
dom=$work/dom.html
log=$work/chromium.log
timeout_s=${CHECK_TIMEOUT_S:-60}

echo "check-report-html: $("$chromium" --version 2>/dev/null | head -n 1 || echo "$chromium")"
echo "check-report-html: opening $url"
status=0
timeout --kill-after=10 "$timeout_s" "$chromium" \
    --headless --no-sandbox --disable-gpu --disable-quic --no-first-run \
    --disable-background-networking --disable-component-update --disable-sync \
    --disable-dev-shm-usage --host-resolver-rules="MAP * ~NOTFOUND" \
    --user-data-dir="$work/profile" \
    --dump-dom "$url" >"$dom" 2>"$log" || status=$?
if [[ $status -ne 0 ]]; then
    if [[ $status -eq 124 || $status -eq 137 ]]; then
        echo "check-report-html: FAIL: Chromium did not finish within ${timeout_s} s" >&2
    else
        echo "check-report-html: FAIL: Chromium exited with status $status" >&2
    fi
    tail -n 20 "$log" >&2 || true
    exit 2
fi
if ! grep -q '<html' "$dom"; then
    echo "check-report-html: FAIL: Chromium dumped no DOM ($(wc -c <"$dom") bytes)" >&2
    tail -n 20 "$log" >&2 || true
    exit 2
fi

# Number of matches of a basic regex in a file (0 when none).
count() {
    { grep -o -- "$1" "$2" || true; } | wc -l
}

failed=0
title=$(sed -n 's:.*<title>\(.*\)</title>.*:\1:p' "$dom" | head -n 1)
echo "check-report-html: DOM dumped: $(wc -c <"$dom") bytes, title: ${title:-(none)}"
sections=$(count '<section id="[^"]*"' "$dom")
echo "check-report-html: sections in the DOM: $sections"

for id in "$@"; do
    if grep -qF "id=\"$id\"" "$dom"; then
        echo "check-report-html: found section id=\"$id\""
    else
        echo "check-report-html: FAIL: section id=\"$id\" not in the rendered DOM" >&2
        failed=1
    fi
done

svg_in_file=$(count '<svg[ >]' "$report")
svg_in_dom=$(count '<svg[ >]' "$dom")
figures=$(count '<figure[ >]' "$dom")
echo "check-report-html: figures: $figures, <svg> elements: $svg_in_dom in the DOM, $svg_in_file in the file"
if [[ $svg_in_file -gt 0 && $svg_in_dom -eq 0 ]]; then
    echo "check-report-html: FAIL: the report has figures but the rendered DOM has no <svg>" >&2
    failed=1
fi

if [[ $failed -ne 0 ]]; then
    echo "check-report-html: FAIL: $report" >&2
    exit 1
fi
echo "check-report-html: OK: $report"
