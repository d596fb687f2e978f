#!/bin/sh
# A demo run twice with nothing changed, as ./mclab demo runs it (each lab program and benchmark
# into OUT/<section>, then mclab-demo into OUT): the second run renders nothing, reuses every
# entry the first one stored, and writes the same images.
#
#   demo_reuses_everything_test.sh WORK_DIR MCLAB_DEMO SECTION=PROGRAM...
set -eu
work=$1 demo=$2
shift 2
fail() {
  echo "FAIL: $*"
  exit 1
}
rm -rf "$work"
mkdir -p "$work/out"

# demo_run N: every program, then the page; their output in work/runN/.
demo_run() {
  logs=$work/run$1
  shift
  mkdir -p "$logs"
  for pair in "$@"; do
    section=${pair%%=*} program=${pair#*=}
    "$program" --quick --out "$work/out/$section" >"$logs/$section.log" 2>&1 ||
      fail "$program failed: $(tail -n 3 "$logs/$section.log")"
  done
  "$demo" --out "$work/out" --spp 1 >"$logs/demo.log" 2>&1 ||
    fail "mclab-demo failed: $(tail -n 3 "$logs/demo.log")"
}
# total N WHAT: the sum of WHAT (rendered or reused) over run N's "render cache:" lines.
total() {
  cat "$work/run$1"/*.log | sed -n "s/^render cache: \([0-9]*\) rendered, \([0-9]*\) reused from .*/\1 \2/p" |
    awk -v what="$2" '{ s += (what == "rendered" ? $1 : $2) } END { print s + 0 }'
}

demo_run 1 "$@"
stored=$(total 1 rendered)
[ "$stored" -gt 0 ] || fail "the first run rendered nothing"
[ "$(total 1 reused)" -eq 0 ] || fail "the first run reused $(total 1 reused) entries from an empty cache"
mkdir "$work/first"
(cd "$work/out" && find . -name '*.png' ! -name 'demo-screenshot.png') | sort >"$work/first/pngs"
while read -r png; do
  mkdir -p "$work/first/$(dirname "$png")"
  cp "$work/out/$png" "$work/first/$png"
done <"$work/first/pngs"

demo_run 2 "$@"
[ "$(total 2 rendered)" -eq 0 ] || fail "the second run rendered $(total 2 rendered): $(grep -h '^render cache: [1-9]' "$work/run2"/*.log)"
[ "$(total 2 reused)" -eq "$stored" ] || fail "the second run reused $(total 2 reused) of the $stored entries stored"
grep -q '^reused ' "$work/run2/demo.log" || fail "mclab-demo does not say which previews it reused"
grep -q '^rendered ' "$work/run2/demo.log" && fail "mclab-demo rendered a preview again"
while read -r png; do
  cmp -s "$work/first/$png" "$work/out/$png" || fail "$png differs from the first run's"
done <"$work/first/pngs"
{ [ -s "$work/out/index.html" ] && [ -s "$work/out/lecture.html" ]; } || fail "no index.html or lecture.html"
echo "ok: $stored entries stored by the first run, all reused by the second; $(wc -l <"$work/first/pngs") images the same"
