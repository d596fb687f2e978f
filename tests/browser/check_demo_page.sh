#!/bin/sh
# The demo page in a real browser: builds a quick demo page in a scratch folder, opens it from a
# file:// URL in headless Chromium, and fails on any image that does not show (a missing file, a
# broken PNG or SVG), any resource that fails to load or is fetched from the network, and any
# script error or console.error. Saves a screenshot of the page.
#
#   check_demo_page.sh --demo MCLAB_DEMO --work DIR [--driver LAB=EXE ...]
#                      [--screenshot FILE ...] [--lecture] [--slides DIR] [--self-test]
#
# --lecture checks lecture.html too, with lecture_checker.js beside page_checker.js: every slide
# by its keys, its figures loaded and large, the series steppers, the wipe, the live estimator
# after 10^4 samples and the browser's estimators in distribution. --slides DIR saves a
# screenshot of every slide at 1920 x 1080 there (slide-01.png, ...).
# --driver runs a lab's driver with --quick into DIR/page/LAB first, so the page has the lab's
# section. --self-test checks the checker instead: a page with a missing PNG, one with a broken
# SVG and one with a console error must each fail, naming the problem.
#
# Exit status: 0 passed, 1 failed, 2 usage error, 77 skipped (no Chromium; CHROMIUM=/path picks
# one, CHROMIUM=none forces the skip). POSIX sh: a fresh Debian has no Python.
set -eu

HERE=$(CDPATH='' cd -- "$(dirname -- "$0")" && pwd -P)
DEMO=""
WORK=""
DRIVERS=""
SHOTS=""
SELF_TEST=0
LECTURE=0
SLIDES=""

die() {
  printf 'check_demo_page: %s\n' "$*" >&2
  exit 2
}

while [ $# -gt 0 ]; do
  case $1 in
  --demo) DEMO=${2:?--demo needs a program}; shift 2 ;;
  --work) WORK=${2:?--work needs a folder}; shift 2 ;;
  --driver) DRIVERS="$DRIVERS ${2:?--driver needs LAB=EXE}"; shift 2 ;;
  --screenshot) SHOTS="$SHOTS ${2:?--screenshot needs a file}"; shift 2 ;;
  --self-test) SELF_TEST=1; shift ;;
  --lecture) LECTURE=1; shift ;;
  --slides) SLIDES=${2:?--slides needs a folder}; shift 2 ;;
  *) die "unknown option '$1'" ;;
  esac
done
if [ -z "$DEMO" ] || [ ! -x "$DEMO" ]; then die "--demo must name the mclab-demo program (got '$DEMO')"; fi
[ -n "$WORK" ] || die "--work is needed"

find_chromium() {
  if [ -n "${CHROMIUM:-}" ]; then
    [ "$CHROMIUM" != none ] && [ -x "$CHROMIUM" ] && printf '%s\n' "$CHROMIUM"
    return
  fi
  for name in chromium chromium-browser google-chrome google-chrome-stable; do
    if command -v "$name" >/dev/null 2>&1; then
      command -v "$name"
      return
    fi
  done
}
BROWSER=$(find_chromium || true)
if [ -z "$BROWSER" ]; then
  echo "SKIPPED: no Chromium found (apt-get install chromium, or set CHROMIUM=/path/to/chromium)"
  exit 77
fi

rm -rf "$WORK"
mkdir -p "$WORK"
WORK=$(CDPATH='' cd -- "$WORK" && pwd -P)

# Chromium with the flags that work in a container as root, a profile of its own, and a time
# limit so that a hung browser fails the test instead of stalling the suite. No host name
# resolves, so nothing the page names can reach the network.
browser() {
  profile=$(mktemp -d "$WORK/profile.XXXXXX")
  set -- --headless --no-sandbox --disable-gpu --disable-quic --no-first-run \
    --disable-background-networking --disable-component-update --disable-sync \
    --disable-dev-shm-usage --host-resolver-rules="MAP * ~NOTFOUND" --user-data-dir="$profile" "$@"
  status=0
  if command -v timeout >/dev/null 2>&1; then
    timeout 120 "$BROWSER" "$@" || status=$?
  else
    "$BROWSER" "$@" || status=$?
  fi
  rm -rf "$profile"
  return $status
}

# A quick demo page in $1: the lab drivers' sections, then the scenes at 1 sample per pixel.
make_page() {
  dir=$1
  mkdir -p "$dir"
  for pair in $DRIVERS; do
    lab=${pair%%=*}
    exe=${pair#*=}
    "$exe" --quick --out "$dir/$lab" >"$WORK/$lab.log" 2>&1 ||
      { echo "FAIL: the lab driver $exe failed:"; cat "$WORK/$lab.log"; return 1; }
  done
  "$DEMO" --out "$dir" --spp 1 >"$WORK/demo.log" 2>&1 ||
    { echo "FAIL: $DEMO failed:"; cat "$WORK/demo.log"; return 1; }
  [ -s "$dir/index.html" ] || { echo "FAIL: $DEMO wrote no index.html"; return 1; }
}

# Checks the page $1/${2:-index.html} (with the checker $3 too, when given); prints "ok: ..." or
# the problems, one a line. Returns 1 when there are problems.
check_page() {
  dir=$1
  page=${2:-index.html}
  extra=${3:-}
  # A copy in the same folder, so that its relative paths resolve as the page's own do, with the
  # checkers as the first thing in <head> (so they see every load error).
  awk -v checker="$HERE/page_checker.js" -v extra="$extra" '
    { print }
    /<head>/ && !done {
      print "<script>"
      while ((getline line < checker) > 0) print line
      if (extra != "") while ((getline line < extra) > 0) print line
      print "</script>"
      done = 1
    }' "$dir/$page" >"$dir/mclab-check.html"
  grep -q 'CHECK-OK' "$dir/mclab-check.html" || { echo "FAIL: $page has no <head>"; return 1; }
  status=0
  browser --enable-logging=stderr --v=1 --virtual-time-budget=5000 --window-size=1920,1080 \
    --dump-dom "file://$dir/mclab-check.html" >"$dir/dom.html" 2>"$dir/browser.log" || status=$?
  rm -f "$dir/mclab-check.html"
  if [ "$status" -ne 0 ]; then
    echo "FAIL: chromium exited with status $status; the end of its log:"
    tail -n 20 "$dir/browser.log"
    return 1
  fi
  problems=$(sed -n '/<pre id="mclab-check">MCLAB-CHECK-FAIL/,/MCLAB-CHECK-END/p' "$dir/dom.html" |
    grep -v 'MCLAB-CHECK-' | sed 's/&amp;/\&/g; s/&lt;/</g; s/&gt;/>/g' || true)
  # Console messages Chromium logs that the page's own hooks may not see (e.g. a load refused).
  console=$(grep ':CONSOLE' "$dir/browser.log" | grep -E 'Uncaught|Error|Failed|Refused|Not allowed' |
    sed 's/^\[[^]]*\] /console: /' || true)
  if [ -n "$problems$console" ]; then
    [ -z "$problems" ] || printf '%s\n' "$problems"
    [ -z "$console" ] || printf '%s\n' "$console"
    return 1
  fi
  ok=$(grep -o 'MCLAB-CHECK-OK [0-9]* images' "$dir/dom.html" || true)
  if [ -z "$ok" ]; then
    echo "FAIL: the checker reported nothing (the page did not finish loading in 5 s of virtual time)"
    return 1
  fi
  echo "ok: ${ok#MCLAB-CHECK-OK }, no load error, no console error"
}

# $1: what was broken; $2: a word the report must contain. The page in $WORK/broken must fail
# ($3 and $4: the page and extra checker, as check_page takes them).
expect_failure() {
  if report=$(check_page "$WORK/broken" "${3:-}" "${4:-}"); then
    echo "FAIL: a page with $1 passed the check: $report"
    return 1
  fi
  if ! printf '%s\n' "$report" | grep -q -- "$2"; then
    echo "FAIL: a page with $1 failed, but the report does not name '$2':"
    printf '%s\n' "$report"
    return 1
  fi
  echo "ok: a page with $1 fails: $(printf '%s\n' "$report" | grep -- "$2" | head -n 1)"
}

if [ "$SELF_TEST" -eq 1 ]; then
  make_page "$WORK/page" || exit 1
  failed=0
  fresh() { rm -rf "$WORK/broken" && cp -R "$WORK/page" "$WORK/broken"; }

  fresh
  png=""
  for f in "$WORK"/broken/scenes/*.png; do
    if [ -f "$f" ]; then png=scenes/${f##*/}; break; fi
  done
  [ -n "$png" ] || { echo "FAIL: the demo page has no PNG to remove"; exit 1; }
  rm "$WORK/broken/$png"
  expect_failure "a missing image ($png)" "$png" || failed=1

  fresh
  svg=""
  for f in "$WORK"/broken/*/*.svg; do
    if [ -f "$f" ]; then svg=${f#"$WORK/broken/"}; break; fi
  done
  if [ -n "$svg" ]; then
    printf '<svg xmlns="http://www.w3.org/2000/svg"><unclosed>\n' >"$WORK/broken/$svg"
    expect_failure "a broken SVG ($svg)" "$svg" || failed=1
  else
    echo "note: no lab section with an SVG on this page; the broken-SVG case is left out"
  fi

  fresh
  sed 's|</body>|<script>console.error("mclab self-test error")</script></body>|' \
    "$WORK/page/index.html" >"$WORK/broken/index.html"
  expect_failure "a console error" "mclab self-test error" || failed=1

  fresh
  sed 's|</body>|<img src="http://mclab.invalid/x.png"></body>|' \
    "$WORK/page/index.html" >"$WORK/broken/index.html"
  expect_failure "an image from the network" "not offline" || failed=1

  if [ "$LECTURE" -eq 1 ]; then
    lecture_checker="$HERE/lecture_checker.js"
    fresh
    sed 's|return s / n;|return s / (n + 1);|' "$WORK/page/lecture.html" >"$WORK/broken/lecture.html"
    expect_failure "a biased live estimator" "plain estimator" lecture.html "$lecture_checker" || failed=1

    fresh
    sed "s|case 'ArrowRight': case 'PageDown': case ' ': show(current + 1); break;||" \
      "$WORK/page/lecture.html" >"$WORK/broken/lecture.html"
    expect_failure "slides the right arrow does not advance" "the right arrow did not" lecture.html \
      "$lecture_checker" || failed=1

    fresh
    sed 's|figure img { width: 100%; height: calc(100% - 5vh);|figure img { width: 10%; height: 10%;|' \
      "$WORK/page/lecture.html" >"$WORK/broken/lecture.html"
    expect_failure "figures shown small" "px high in a" lecture.html "$lecture_checker" || failed=1
  fi

  [ "$failed" -eq 0 ] && echo "PASSED: every broken page was caught" && exit 0
  exit 1
fi

make_page "$WORK/page" || exit 1
if ! report=$(check_page "$WORK/page"); then
  echo "FAIL: the demo page ($WORK/page/index.html) has problems:"
  printf '%s\n' "$report"
  exit 1
fi
echo "$report"
if [ "$LECTURE" -eq 1 ]; then
  if ! report=$(check_page "$WORK/page" lecture.html "$HERE/lecture_checker.js"); then
    echo "FAIL: the lecture ($WORK/page/lecture.html) has problems:"
    printf '%s\n' "$report"
    exit 1
  fi
  echo "lecture: $report"
fi
if [ -n "$SLIDES" ]; then
  mkdir -p "$SLIDES"
  count=$(grep -c '<section class="slide"' "$WORK/page/lecture.html" || true)
  i=1
  while [ "$i" -le "$count" ]; do
    shot=$(printf '%s/slide-%02d.png' "$SLIDES" "$i")
    browser --window-size=1920,1080 --hide-scrollbars --virtual-time-budget=3000 --screenshot="$shot" \
      "file://$WORK/page/lecture.html#$i" >"$WORK/slide.log" 2>&1 || true
    [ -s "$shot" ] || { echo "FAIL: no screenshot of slide $i; the end of Chromium's log:"; tail -n 20 "$WORK/slide.log"; exit 1; }
    i=$((i + 1))
  done
  echo "slides: $count screenshots at 1920 x 1080 in $SLIDES"
fi

# The screenshot: the top of the page at a laptop's width, taken once and copied.
if [ -n "$SHOTS" ]; then
  browser --window-size=1280,3200 --hide-scrollbars --virtual-time-budget=5000 --screenshot="$WORK/screenshot.png" \
    "file://$WORK/page/index.html" >"$WORK/screenshot.log" 2>&1 || true
  if [ ! -s "$WORK/screenshot.png" ]; then
    echo "FAIL: Chromium wrote no screenshot; the end of its log:"
    tail -n 20 "$WORK/screenshot.log"
    exit 1
  fi
  for shot in $SHOTS; do
    mkdir -p "$(dirname -- "$shot")"
    cp "$WORK/screenshot.png" "$shot"
    echo "screenshot: $shot"
  done
fi
echo "PASSED"
