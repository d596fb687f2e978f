#!/bin/sh
# demo_lists_every_lab.sh DEMO OUT LABS DRIVER...: the demo page lists every lab of LABS. Runs
# each lab program DRIVER (the student's, built from labs/) into OUT/<lab>, leaves the other labs
# without a section, then writes the page with no scenes. On the page: every lab has a heading
# "Lab N..."; a driver that stopped at a function not written yet ("is not implemented yet") is
# "Lab N: <function> not written yet"; a lab whose program did not run is "Lab N (NN_name): not
# shown". A driver that ran to the end (the lab is written) must have left a section with content.
set -u
DEMO=$1 OUT=$2 LABS=$3
shift 3
fail() {
  printf 'FAIL: %s\n' "$*" >&2
  exit 1
}
rm -rf "$OUT"
mkdir -p "$OUT/no-scenes" || fail "cannot create $OUT"
ran=""
for driver in "$@"; do
  lab=$(basename "$driver" | sed 's/^lab//; s/_solution$//')
  ran="$ran $lab"
  if "$driver" --quick --out "$OUT/$lab" >"$OUT/$lab.log" 2>&1; then
    grep -q '"file"' "$OUT/$lab/section.json" || fail "$lab ran to the end but its section shows nothing"
  else
    grep -q 'is not implemented yet' "$OUT/$lab.log" || { cat "$OUT/$lab.log"; fail "$lab failed otherwise than 'not implemented'"; }
    grep -q 'not written yet' "$OUT/$lab/section.json" || fail "$lab stopped at a function not written yet, and its section does not say so"
  fi
done
"$DEMO" --out "$OUT" --scenes "$OUT/no-scenes" --labs "$LABS" >"$OUT/demo.log" 2>&1 || { cat "$OUT/demo.log"; fail "mclab-demo failed"; }
page=$OUT/index.html
for dir in "$LABS"/[0-9][0-9]_*/; do
  lab=$(basename "$dir")
  n=$(printf '%s' "$lab" | sed 's/^0*\([0-9]*\)_.*/\1/')
  heading=$(grep -o "<h2>Lab ${n}[: (][^<]*</h2>" "$page") || fail "the page has no heading for lab $n ($lab)"
  case " $ran " in
  *" $lab "*)
    if grep -q 'is not implemented yet' "$OUT/$lab.log"; then
      case $heading in *"not written yet"*) ;; *) fail "lab $n is not written, but the page says: $heading" ;; esac
    fi
    ;;
  *) case $heading in *"($lab): not shown"*) ;; *) fail "lab $n left no section, but the page says: $heading" ;; esac ;;
  esac
  printf 'ok  %s\n' "$heading"
done
