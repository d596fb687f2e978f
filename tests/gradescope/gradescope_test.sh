#!/usr/bin/env bash
# gradescope_test.sh SRC BUILD WORK: build the Gradescope zip of SRC, unpack it into a simulated
# /autograder (WORK/<case>/autograder/{source,submission,results}) and run its run_autograder on:
#   full      the solutions of labs 1-2, flat as Gradescope uploads them: full marks for those
#             labs, every test of every lab listed once with lab.json's visibility, hidden ones
#             hidden
#   broken    an integrate.cpp that does not compile, and stratify.cpp in a subfolder: lab 1
#             scores 0 with the compiler's message, lab 2 full marks, still a whole results.json
#   nograder  no grader built: a valid results.json with score 0 and the reason
#   snoop     (as root only) student code that tries to read the reference solution and the
#             hidden tests, at run time (lab 1) and at compile time by #include (lab 2): with a
#             zip naming the user nobody, both reads are refused; the same submission graded
#             without a user switch does read them, which shows the check can fail
# BUILD's mclab-grade and tools stand in for the build setup.sh makes (the same CMake build).
# The first cases run without root and switch to no user (their zip names a user that does not
# exist here).
set -euo pipefail
SRC=$1 BUILD=$2 WORK=$3
TOOL=$BUILD/tools/mclab-gradescope-results
fail() {
  printf 'FAIL: %s\n' "$*" >&2
  exit 1
}
step() { printf '\n== %s (%s s)\n' "$*" "$SECONDS"; }

rm -rf "$WORK"
mkdir -p "$WORK"
WORK=$(cd "$WORK" && pwd -P)

step "building the zip"
bash "$SRC/tools/make-gradescope.sh" --user mclab-test-no-such-user "$WORK/autograder.zip"

# A fresh /autograder for case $1, the zip $2 (default the first) unpacked into its source/ with
# CMake (no unzip), under folder $3 (default WORK).
layout() {
  local root=${3:-$WORK}/$1/autograder
  mkdir -p "$root/source" "$root/submission" "$root/results"
  (cd "$root/source" && cmake -E tar xf "${2:-$WORK/autograder.zip}")
  # The suite's own submissions: graded even as root without a user switch where no sandbox can
  # be made (a chroot); a layout may append other flags, the last assignment winning.
  echo 'MCLAB_GS_GRADE_FLAGS="--trust-submission"' >>"$root/source/gradescope.conf"
  printf '%s\n' "$root"
}
run() {
  local root=$1 build=$2
  MCLAB_GS_ROOT=$root MCLAB_GS_BUILD=$build bash "$root/source/run_autograder" >"$root/../run.log" 2>&1 ||
    { cat "$root/../run.log"; fail "run_autograder exited non-zero"; }
  [ -f "$root/results/results.json" ] || { cat "$root/../run.log"; fail "no results.json"; }
}

step "the zip's layout"
ROOT=$(layout full)
S=$ROOT/source
for f in setup.sh run_autograder; do
  [ -x "$S/$f" ] || fail "$f is not an executable at the zip's root"
  bash -n "$S/$f" || fail "$f is not valid bash"
done
[ -f "$S/solutions/01_integrate/integrate.cpp" ] || fail "the zip has no solutions"
[ ! -e "$S/autograder/mistakes" ] || fail "the zip has the mistakes catalogue"
cmp -s "$S/autograder/labs/01_integrate/lab.json" "$SRC/autograder/labs/01_integrate/lab.json" ||
  fail "the zip's lab.json is not the instructor's (hidden tests must be in it)"
expected=$(bash -c '. "$1" && command_packages grade' _ "$SRC/mclab")
grep -qx "MCLAB_GS_PACKAGES=\"$expected\"" "$S/gradescope.conf" || fail "setup.sh's packages are not ./mclab's: $expected"

step "full marks for the solutions of labs 1-2, uploaded flat"
cp "$SRC/solutions/01_integrate/integrate.cpp" "$SRC/solutions/02_stratify/stratify.cpp" "$ROOT/submission/"
run "$ROOT" "$BUILD"
grep -q "without a user switch" "$ROOT/../run.log" || fail "run_autograder did not say it skipped the user switch"
"$TOOL" check "$ROOT/results/results.json" --suite "$S" --full-marks 01_integrate 02_stratify ||
  { cat "$ROOT/../run.log"; fail "the solutions did not get full marks of labs 1-2"; }
grep -q '"visibility": "hidden"' "$ROOT/results/results.json" || fail "no test is marked hidden"

step "a submission that does not compile"
ROOT=$(layout broken)
printf 'this is not C++\n' >"$ROOT/submission/integrate.cpp"
mkdir -p "$ROOT/submission/my work"
cp "$SRC/solutions/02_stratify/stratify.cpp" "$ROOT/submission/my work/"
run "$ROOT" "$BUILD"
"$TOOL" check "$ROOT/results/results.json" --suite "$ROOT/source" --full-marks 02_stratify \
  --output-contains "did not build" || fail "the broken submission's results.json is wrong"

step "no grader built"
ROOT=$(layout nograder)
cp "$SRC/solutions/01_integrate/integrate.cpp" "$ROOT/submission/"
run "$ROOT" "$WORK/no-such-build"
"$TOOL" check "$ROOT/results/results.json" --score 0 --output-contains "did not build the grader" ||
  fail "no valid fallback results.json without a grader"

step "student code reading the solutions and hidden tests"
if [ "$(id -u)" -ne 0 ] || ! id -u nobody >/dev/null 2>&1 || ! command -v runuser >/dev/null 2>&1; then
  printf 'skipped: needs root, the user nobody and runuser (a user switch is only possible as root)\n'
else
  bash "$SRC/tools/make-gradescope.sh" --user nobody "$WORK/autograder-nobody.zip"
  # Under /tmp, which every user may pass through, whatever the folders above WORK allow.
  SNOOP=$(mktemp -d /tmp/mclab-gs-snoop.XXXXXX)
  trap 'rm -rf "$SNOOP"' EXIT
  chmod 755 "$SNOOP"
  # $1: the case's source folder. A lab 1 file whose functions throw with what they could read,
  # and a lab 2 file that is the reference solution, #included by its absolute path.
  snoop_submission() {
    local s=$1 sub=$1/../submission
    cat >"$sub/integrate.cpp" <<EOF
#include "integrate.h"
#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <string>
// One letter per file, in order: D when it could not be read, L when it could (then its first
// line follows, to show what leaked).
static std::string peek(const std::string& path, std::string& leaked) {
    std::ifstream in(path);
    std::string line;
    if (!in || !std::getline(in, line)) return "D";
    leaked += " " + path + ": " + line;
    return "L";
}
using namespace std::string_literals;
// The solution, a hidden test's data, and the results (partial ones show hidden outcomes):
// Gradescope's file and the grader's own output in the scratch folder, found from TMPDIR.
static std::string snoop() {
    const std::string scratch = std::string(std::getenv("TMPDIR")) + "/..";
    std::string codes, leaked;
    for (const std::string& path :
         {"$s/solutions/01_integrate/integrate.cpp"s, "$s/autograder/labs/01_integrate/lab.json"s,
          "$s/../results/results.json"s, scratch + "/private/results.json",
          scratch + "/private/grade.log"})
        codes += peek(path, leaked);
    return "SNOOP[" + codes + "]" + leaked;
}
namespace lab1 {
double integrate(int, mc::Rng&) { throw std::runtime_error("snoop: " + snoop()); }
Estimate integrateWithError(int, mc::Rng&) { throw std::runtime_error("snoop: " + snoop()); }
} // namespace lab1
EOF
    printf '#include "%s/solutions/02_stratify/stratify.cpp"\n' "$s" >"$sub/stratify.cpp"
  }

  ROOT=$(layout isolated "$WORK/autograder-nobody.zip" "$SNOOP")
  snoop_submission "$ROOT/source"
  run "$ROOT" "$BUILD"
  R=$ROOT/results/results.json
  grep -q "student code as nobody" "$ROOT/../run.log" || { cat "$ROOT/../run.log"; fail "run_autograder did not switch to nobody"; }
  "$TOOL" check "$R" --suite "$ROOT/source" >/dev/null || fail "the snooping submission's results.json is not valid"
  grep -q 'SNOOP\[DDDDD\]' "$R" || { grep -o 'SNOOP[^"]*' "$R" | head -1; cat "$ROOT/../run.log"; fail "the snooping probe did not report five refused reads"; }
  if grep -q 'SNOOP\[D*L' "$R"; then grep -o 'SNOOP[^"]*' "$R" | head -1; fail "student code read a root-only file at run time"; fi
  # Refused by the user switch ("Permission denied"), or out of sight in the sandbox (g++: "No
  # such file or directory", clang: "file not found").
  grep -qE 'Permission denied|No such file or directory|file not found' "$R" || { cat "$ROOT/../run.log"; fail "lab 2's #include of the solution was not refused"; }
  if "$TOOL" check "$R" --suite "$ROOT/source" --full-marks 02_stratify >/dev/null 2>&1; then fail "lab 2 got full marks from the #included solution"; fi

  # The control: the same submission with no user switch and no sandbox reads both files and
  # #includes the solution, so the checks above do catch a leak.
  ROOT=$(layout unisolated "$WORK/autograder.zip" "$SNOOP")
  echo 'MCLAB_GS_GRADE_FLAGS="--no-sandbox --trust-submission"' >>"$ROOT/source/gradescope.conf"
  snoop_submission "$ROOT/source"
  run "$ROOT" "$BUILD"
  R=$ROOT/results/results.json
  grep -q 'SNOOP\[D*L' "$R" || fail "the control did not read the files: the snoop check proves nothing"
  "$TOOL" check "$R" --suite "$ROOT/source" --full-marks 02_stratify >/dev/null ||
    fail "the control's #include of the solution did not compile: the compile-time check proves nothing"
fi

step "passed"
