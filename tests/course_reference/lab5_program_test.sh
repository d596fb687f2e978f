#!/bin/sh
# lab5_program_test.sh PROGRAM OUTDIR EXPECT: runs a lab 5 program with --quick and checks that it
# measures against the course's reference and what its relMSE table says at 16 samples.
#   EXPECT = correct      the cone's relMSE < 0.01 and the area estimator's < 0.5 in every scene
#   EXPECT = cone-wrong   the cone's relMSE > 0.1 (a wrong cone estimator, against the course's
#                         reference, looks wrong) and the area estimator's < 0.5 (a correct one
#                         looks right), in every scene
# The area estimator's relMSE at 16 samples is 0.07 to 0.14 (noise), the correct cone's below
# 0.003, the cone with conePdf missing its 2π 0.44 to 0.48 (its image is 2π times too dark:
# (1 - 1/2π)² = 0.71 where the light is bright). Against the student's own cone render, as the
# program once measured, the wrong cone would look near perfect and the area estimator broken.
set -eu
prog=$1 out=$2 expect=$3
fail() {
  printf 'FAIL: %s\n' "$*"
  exit 1
}
rm -rf "$out"
if ! log=$("$prog" --quick --out "$out" 2>&1); then
  printf '%s\n' "$log"
  fail "the program failed"
fi
printf '%s\n' "$log"
n=$(printf '%s\n' "$log" | grep -c 'reference: course') || true
[ "$n" -eq 3 ] || fail "'reference: course' printed $n times, expected once per scene (3)"
if printf '%s\n' "$log" | grep -q 'reference: your own'; then fail "a scene fell back to its own reference"; fi
for scene in lab5_small lab5_medium lab5_large; do
  [ -s "$out/compare_$scene.png" ] || fail "no $out/compare_$scene.png"
done
# table.txt: scene, strategy (words), samples, cpu s, wall s, relMSE, measured (now or earlier).
awk -v expect="$expect" '
  NR > 1 && $(NF-4) == 16 {
    strategy = $2
    e = $(NF-1) + 0
    printf "%s %s relMSE %.3e\n", $1, strategy, e
    if (strategy == "cone") { cones++; if ((expect == "correct" && !(e < 0.01)) || (expect == "cone-wrong" && !(e > 0.1))) bad = bad " " $1 ":cone=" $(NF-1) }
    if (strategy == "sphere") { areas++; if (!(e < 0.5)) bad = bad " " $1 ":area=" $(NF-1) }
  }
  END {
    if (cones != 3 || areas != 3) { print "FAIL: expected 3 cone and 3 area rows at 16 samples, found " cones + 0 " and " areas + 0; exit 1 }
    if (bad != "") { print "FAIL: relMSE out of bounds for " expect ":" bad; exit 1 }
    print "ok: " expect
  }' "$out/table.txt"
