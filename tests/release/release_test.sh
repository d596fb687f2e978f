#!/usr/bin/env bash
# release_test.sh SRC WORK STRIP RESULTS_TOOL CXX: cut a student release of SRC into WORK/tree and
# check it: nothing the student must not get (solutions/, the mistakes catalogue, tests that are
# not visible, their reference images); the student's README (starts at docs/labs/01_integrate.md,
# a row a lab, no instructor material) and ./mclab test's note that it does not test the labs;
# the handout test against the release's lab.json files; and, built from scratch with the same
# compiler, that `./mclab demo` writes its page although no lab is implemented, and `./mclab
# grade` grades the skeleton 0 ("not implemented") with exit status 0 and a valid results.json.
set -euo pipefail
SRC=$1 WORK=$2 STRIP=$3 RESULTS_TOOL=$4 CXX=$5
fail() {
  printf 'FAIL: %s\n' "$*" >&2
  exit 1
}
step() { printf '\n== %s (%s s)\n' "$*" "$SECONDS"; }

rm -rf "$WORK"
mkdir -p "$WORK"
WORK=$(cd "$WORK" && pwd -P)
TREE=$WORK/tree

step "cutting the release"
MCLAB_STRIP_HIDDEN=$STRIP bash "$SRC/tools/make-release.sh" "$TREE"

step "what it leaves out"
[ ! -e "$TREE/solutions" ] || fail "the release has solutions/"
[ ! -e "$TREE/autograder/mistakes" ] || fail "the release has autograder/mistakes/"
[ ! -e "$TREE/.git" ] || fail "the release has .git"
[ ! -e "$TREE/build" ] || fail "the release has build/"
for spec in "$SRC"/autograder/labs/*/lab.json; do
  lab=$(basename "$(dirname "$spec")")
  out=$TREE/autograder/labs/$lab/lab.json
  [ -f "$out" ] || fail "no $lab/lab.json in the release"
  # Lists as " a b c " and matched with case: no pipes into grep -q, whose early exit can fail a
  # pipeline under pipefail.
  released_ids=" $("$STRIP" --ids "$out" | cut -d' ' -f1 | tr '\n' ' ')"
  while read -r id visibility; do
    case $released_ids in
    *" $id "*) [ "$visibility" = visible ] || fail "$lab: the $visibility test $id is in the release" ;;
    *) [ "$visibility" != visible ] || fail "$lab: the visible test $id is missing" ;;
    esac
  done < <("$STRIP" --ids "$spec")
  # Only the reference images of visible tests, and all of those the source tree has.
  visible_refs=" $("$STRIP" --references "$spec" | tr '\n' ' ')"
  for f in "$TREE/autograder/references/$lab"/*; do
    [ -e "$f" ] || continue
    name=$(basename "$f")
    name=${name%%.*}
    case $visible_refs in *" $name "*) ;; *) fail "$lab: reference $name is not used by a visible test" ;; esac
  done
  for name in $visible_refs; do
    if [ -f "$SRC/autograder/references/$lab/$name.json" ]; then
      [ -f "$TREE/autograder/references/$lab/$name.mean.pfm" ] || fail "$lab: the reference $name of a visible test is missing"
    fi
  done
done
# The lab programs' course references, every one, as in the source tree (they are no test's
# data; the lab programs of labs 4-6 measure against them).
(cd "$SRC" && find autograder/references/course -type f -name '*.mcref' 2>/dev/null) | while read -r f; do
  cmp -s "$SRC/$f" "$TREE/$f" || fail "the course reference $f is missing from the release or differs"
done
# The skeletons exactly as in labs/.
(cd "$SRC" && find labs -type f) | while read -r f; do
  cmp -s "$SRC/$f" "$TREE/$f" || fail "$f differs from the source tree's"
done

step "the student's README and ./mclab test's closing note"
readme=$TREE/README.md
[ -s "$readme" ] || fail "the release has no README.md"
grep -q 'docs/labs/01_integrate\.md' "$readme" || fail "the student's README does not say to start with docs/labs/01_integrate.md"
if grep -n -i 'solutions/\|mistakes/\|catalogue' "$readme" >&2; then
  fail "the student's README names instructor material (above)"
fi
for spec in "$TREE"/autograder/labs/*/lab.json; do
  lab=$(basename "$(dirname "$spec")")
  grep -q "(docs/labs/$lab\.md)" "$readme" || fail "the student's README has no row linking docs/labs/$lab.md"
done
if grep -q '@LABS@' "$readme"; then fail "the student's README still holds the placeholder @LABS@"; fi
grep -q "not your labs" "$TREE/mclab" || fail "the release's ./mclab test does not say that it does not test the labs"
if cmp -s "$SRC/README.md" "$readme"; then fail "the release's README is the instructor's"; fi

step "configuring the whole release (tests and benchmarks included) finds every file it names"
# -O1: this build only runs the handout test below.
cmake -S "$TREE" -B "$WORK/configure-check" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_CXX_FLAGS_RELEASE="-O1 -DNDEBUG" \
  -DCMAKE_CXX_COMPILER="$CXX" >"$WORK/configure-check.log" 2>&1 ||
  { tail -n 30 "$WORK/configure-check.log"; fail "the release does not configure"; }

step "the handouts agree with the release's lab.json files (hidden tests gone)"
cmake --build "$WORK/configure-check" --target mclab_handout_tests >"$WORK/handout_tests-build.log" 2>&1 ||
  { tail -n 30 "$WORK/handout_tests-build.log"; fail "the release's handout test does not build"; }
"$WORK/configure-check/tests/mclab_handout_tests" "[handouts]" >"$WORK/handouts.log" 2>&1 ||
  { cat "$WORK/handouts.log"; fail "the handout test fails in the release"; }

step "building it (grader, demo, lab programs) and writing the demo page with ./mclab demo"
# Configured ahead of ./mclab (which then keeps this configuration): the same compiler, no Catch2
# tests or benchmarks, which the student builds but this test does not need, and -O1, which
# compiles faster: every lab here is a skeleton that stops at once, and probes are compiled by
# the grader with its own flags.
cmake -S "$TREE" -B "$TREE/build/release" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_CXX_FLAGS_RELEASE="-O1 -DNDEBUG" \
  -DCMAKE_CXX_COMPILER="$CXX" -DMCLAB_BUILD_TESTS=OFF -DMCLAB_BUILD_BENCH=OFF >/dev/null
(cd "$WORK" && bash "$TREE/mclab" demo --out demo) >"$WORK/demo.log" 2>&1 ||
  { tail -n 40 "$WORK/demo.log"; fail "./mclab demo failed in the release"; }
[ -s "$WORK/demo/index.html" ] || fail "./mclab demo wrote no index.html"
grep -q "not implemented" "$WORK/demo.log" || { cat "$WORK/demo.log"; fail "the lab drivers did not say 'not implemented'"; }
[ ! -e "$TREE/build/release/labs/lab01_integrate_solution" ] || fail "the release built a solution driver"

step "grading the skeleton with ./mclab grade"
rc=0
# --trust-submission: the skeleton is the suite's own code, graded even as root where no sandbox
# can be made (a chroot).
(cd "$WORK" && bash "$TREE/mclab" grade --json results.json --no-color --trust-submission) >"$WORK/grade.log" 2>&1 || rc=$?
[ "$rc" -eq 0 ] || { tail -n 40 "$WORK/grade.log"; fail "./mclab grade exited $rc on the skeleton"; }
grep -qi "not implemented" "$WORK/grade.log" || { tail -n 40 "$WORK/grade.log"; fail "the grade report does not say 'not implemented'"; }
"$RESULTS_TOOL" check "$WORK/results.json" --suite "$TREE" --score 0 ||
  fail "the skeleton's results.json is not a complete 0"
if grep -q '"visibility": "hidden"' "$WORK/results.json"; then fail "results.json lists a hidden test"; fi

step "grading labs 2 and 4 with a lab 2 that does not compile"
# Lab 4 uses the student's own lab 2 in a release: it cannot build either, and its report points
# to lab 2's errors instead of printing them again.
mkdir -p "$WORK/broken/02_stratify" "$WORK/broken/04_area_light"
cp "$TREE/labs/02_stratify/stratify.cpp" "$WORK/broken/02_stratify/stratify.cpp"
cp "$TREE/labs/04_area_light/area_light.cpp" "$WORK/broken/04_area_light/area_light.cpp"
echo "this line does not compile" >>"$WORK/broken/02_stratify/stratify.cpp"
rc=0
(cd "$WORK" && bash "$TREE/mclab" grade --submission broken --lab 2 4 --no-color --trust-submission) \
  >"$WORK/broken.log" 2>&1 || rc=$?
[ "$rc" -eq 0 ] || { tail -n 40 "$WORK/broken.log"; fail "./mclab grade exited $rc with a broken lab 2"; }
errors=$(grep -c "this line does not compile" "$WORK/broken.log" || true)
[ "$errors" -eq 1 ] || { cat "$WORK/broken.log"; fail "the compiler's error is printed $errors times, not once"; }
grep -q "this lab uses .*02_stratify/stratify.cpp, which does not compile" "$WORK/broken.log" ||
  { cat "$WORK/broken.log"; fail "lab 4's report does not point to lab 2's errors"; }

step "passed"
