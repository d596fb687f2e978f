#!/usr/bin/env bash
# make-release.sh OUTDIR: write the tree a student receives (./mclab release OUTDIR runs it).
#
# OUTDIR gets everything needed to build, run the labs, the demo and the grader, as plain files
# (no git needed): common/, apps/, labs/ (the skeletons as they are), autograder/ (the grader and
# its judges), scenes/, docs/, tests/, bench/, the build files and ./mclab. Left out:
#   solutions/                 the reference solutions
#   autograder/mistakes/       the catalogue of common mistakes (instructor material)
#   non-visible tests          every autograder/labs/<lab>/lab.json keeps only its tests whose
#                              visibility is "visible" (hidden, after_due_date, after_published go)
#   their reference images     autograder/references/<lab>/ keeps only the images that a visible
#                              test compares with
# (the course's references of the lab programs, autograder/references/course/, all ship: they
# are no test's data, and the lab programs of labs 4-6 measure the student's error against them)
#   build/, out/, .git         build products and history
# and two files are written for the student in place of the instructor's:
#   README.md                  from tools/student-readme.md: where to start, the edit-run-grade
#                              loop, what ./mclab test checks (the course's code, not the labs)
#   mclab                      ./mclab test ends by saying what it tested
# docs/release.md says why, and what a release's grader does without solutions/.
#
# Environment: MCLAB_STRIP_HIDDEN, the mclab-strip-hidden program to use (default: the one in
# build/release, else it is compiled into a temporary folder with $CXX or c++).
# Kept to bash 3.2 and POSIX tools, like ./mclab.
set -euo pipefail

say() { printf 'make-release: %s\n' "$*"; }
die() {
  printf 'make-release: %s\n' "$*" >&2
  exit 1
}

if [ $# -ne 1 ] || [ -z "$1" ]; then
  printf 'usage: tools/make-release.sh OUTDIR   (OUTDIR must not exist, or be empty)\n' >&2
  exit 2
fi
ROOT=$(CDPATH='' cd -- "$(dirname -- "${BASH_SOURCE[0]}")/.." && pwd -P)
OUT=$1
case $OUT in /*) ;; *) OUT=$PWD/$OUT ;; esac

if [ -e "$OUT" ] && [ -n "$(ls -A "$OUT" 2>/dev/null)" ]; then
  die "$OUT exists and is not empty; give a new folder"
fi
mkdir -p "$OUT" || die "cannot create $OUT"
OUT=$(CDPATH='' cd -- "$OUT" && pwd -P)
[ "$OUT" != "$ROOT" ] || die "OUTDIR is the source tree itself"
# OUTDIR inside the tree (e.g. ./release): never copy it into itself.
OUT_REL=""
case $OUT/ in "$ROOT"/*) OUT_REL=${OUT#"$ROOT"/} ;; esac

SCRATCH=$(mktemp -d "${TMPDIR:-/tmp}/mclab-release.XXXXXX")
trap 'rm -rf "$SCRATCH"' EXIT

# ---------------------------------------------------------------------------------------------
# The filter of lab.json files.
STRIP=${MCLAB_STRIP_HIDDEN:-}
if [ -z "$STRIP" ]; then
  if [ -x "$ROOT/build/release/tools/mclab-strip-hidden" ] &&
    [ "$ROOT/build/release/tools/mclab-strip-hidden" -nt "$ROOT/tools/strip_hidden.cpp" ]; then
    STRIP=$ROOT/build/release/tools/mclab-strip-hidden
  else
    STRIP=$SCRATCH/mclab-strip-hidden
    say "compiling tools/strip_hidden.cpp"
    "${CXX:-c++}" -std=c++17 -O1 -o "$STRIP" "$ROOT/tools/strip_hidden.cpp" ||
      die "could not compile tools/strip_hidden.cpp (needs a C++17 compiler and nlohmann-json3-dev); or set MCLAB_STRIP_HIDDEN"
  fi
fi
[ -x "$STRIP" ] || die "$STRIP is not a program (MCLAB_STRIP_HIDDEN)"

# ---------------------------------------------------------------------------------------------
# The files: what git knows (tracked, and new files not ignored) when this is a git tree, else
# everything but the build products.
LIST=$SCRATCH/files
if command -v git >/dev/null 2>&1 && git -C "$ROOT" rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  git -C "$ROOT" ls-files --cached --others --exclude-standard >"$LIST.all"
else
  (cd "$ROOT" && find . \( -name .git -o -path ./build -o -path ./out \) -prune -o \( -type f -o -type l \) -print |
    sed 's|^\./||') >"$LIST.all"
fi

# Paths left out (see the header); lab.json files and references are written below.
excluded() {
  case $1 in
  solutions/* | autograder/mistakes/* | autograder/references/* | build/* | out/* | .git/* | .git) return 0 ;;
  autograder/labs/*/lab.json) return 0 ;;
  README.md | tools/student-readme.md) return 0 ;;
  esac
  if [ -n "$OUT_REL" ]; then
    case $1 in "$OUT_REL"/*) return 0 ;; esac
  fi
  return 1
}

count=0
while IFS= read -r rel; do
  [ -n "$rel" ] || continue
  excluded "$rel" && continue
  # Tracked but deleted in the work tree: nothing to copy.
  [ -f "$ROOT/$rel" ] || continue
  mkdir -p "$OUT/$(dirname -- "$rel")"
  cp -p "$ROOT/$rel" "$OUT/$rel" || die "cannot copy $rel"
  count=$((count + 1))
done <"$LIST.all"

# ---------------------------------------------------------------------------------------------
# Grading data: visible tests only, and the reference images those tests need.
tests_kept=0
for spec in "$ROOT"/autograder/labs/*/lab.json; do
  [ -f "$spec" ] || continue
  lab=$(basename "$(dirname "$spec")")
  mkdir -p "$OUT/autograder/labs/$lab"
  "$STRIP" "$spec" "$OUT/autograder/labs/$lab/lab.json" || die "could not filter $spec"
  refs=$("$STRIP" --references "$spec") || die "could not list the reference images of $spec"
  for name in $refs; do
    found=0
    for f in "$ROOT/autograder/references/$lab/$name".*; do
      [ -f "$f" ] || continue
      mkdir -p "$OUT/autograder/references/$lab"
      cp -p "$f" "$OUT/autograder/references/$lab/" || die "cannot copy $f"
      found=1
    done
    [ "$found" -eq 1 ] || say "warning: a visible test of $lab compares with '$name', which has no reference in autograder/references/$lab/ (mclab-references makes it)" >&2
  done
  tests_kept=$((tests_kept + $(grep -c '"id"' "$OUT/autograder/labs/$lab/lab.json" || true)))
done

# The lab programs' course references: every one, as the lab programs of labs 4-6 read them
# (docs/release.md, "Course references"). Only *.mcref files: nothing else belongs there.
course_refs=0
if [ -d "$ROOT/autograder/references/course" ]; then
  for f in "$ROOT"/autograder/references/course/*/*.mcref; do
    [ -f "$f" ] || continue
    rel=${f#"$ROOT"/}
    mkdir -p "$OUT/$(dirname -- "$rel")"
    cp -p "$f" "$OUT/$rel" || die "cannot copy $rel"
    course_refs=$((course_refs + 1))
  done
fi

# ---------------------------------------------------------------------------------------------
# The student's README: tools/student-readme.md with @LABS@ replaced by one row a lab, from the
# lab.json files (the lab, the file to edit, the handout).
TEMPLATE=$ROOT/tools/student-readme.md
[ -f "$TEMPLATE" ] || die "no $TEMPLATE (the student's README)"
: >"$SCRATCH/labs.md"
for spec in "$OUT"/autograder/labs/*/lab.json; do
  lab=$(basename "$(dirname "$spec")")
  number=${lab%%_*}
  number=${number#0}
  # "title": "...", and the first of "student_files": ["a.cpp", ...], read with sed (no jq).
  title=$(sed -n 's/^ *"title": *"\([^"]*\)".*/\1/p' "$spec" | head -n 1)
  file=$(sed -n 's/^ *"student_files": *\[ *"\([^"]*\)".*/\1/p' "$spec" | head -n 1)
  if [ -z "$title" ] || [ -z "$file" ]; then die "cannot read the title and student_files of $spec"; fi
  handout=docs/labs/$lab.md
  [ -f "$OUT/$handout" ] || die "lab $lab has no handout $handout"
  # shellcheck disable=SC2016 # the backquotes are Markdown's
  printf '| %s | `labs/%s/%s` | [%s](%s) |\n' "$number" "$lab" "$file" "$title" "$handout" >>"$SCRATCH/labs.md"
done
while IFS= read -r line || [ -n "$line" ]; do
  if [ "$line" = "@LABS@" ]; then cat "$SCRATCH/labs.md"; else printf '%s\n' "$line"; fi
done <"$TEMPLATE" >"$OUT/README.md"

# ./mclab test, after its "N passed, M failed", says what it did not test. Inserted into the
# release's copy of ./mclab after the line of cmd_test that prints the summary.
NOTE='  say "these tests check the ray tracer and the course'"'"'s code, not your labs: grade your labs with ./mclab grade"'
awk -v note="$NOTE" '
  /^cmd_test\(\) \{$/ { inside = 1 }
  inside && /^}$/ { inside = 0 }
  { print }
  inside && /^  echo "\$summary"$/ { print note; done = 1 }
  END { exit done ? 0 : 1 }
' "$ROOT/mclab" >"$SCRATCH/mclab" ||
  die "internal error: ./mclab has no line echo \"\$summary\" in cmd_test, after which the release says what ./mclab test checks"
cat "$SCRATCH/mclab" >"$OUT/mclab"

# What this release was cut from, for the instructor answering a student's question.
{
  printf 'mclab student release, cut %s\n' "$(date -u +%Y-%m-%dT%H:%M:%SZ)"
  if command -v git >/dev/null 2>&1 && git -C "$ROOT" rev-parse HEAD >/dev/null 2>&1; then
    printf 'from commit %s%s\n' "$(git -C "$ROOT" rev-parse HEAD)" \
      "$(git -C "$ROOT" diff --quiet HEAD 2>/dev/null || echo ' (with uncommitted changes)')"
  fi
} >"$OUT/RELEASE"

# Checks of what must never ship.
[ ! -e "$OUT/solutions" ] || die "internal error: solutions/ was copied"
[ ! -e "$OUT/autograder/mistakes" ] || die "internal error: autograder/mistakes/ was copied"
if grep -n -i 'solutions/\|autograder/mistakes\|catalogue' "$OUT/README.md" >&2; then
  die "internal error: the student's README (tools/student-readme.md) names instructor material (above)"
fi
for spec in "$OUT"/autograder/labs/*/lab.json; do
  if ! "$STRIP" "$spec" "$SCRATCH/recheck.json" || ! cmp -s "$spec" "$SCRATCH/recheck.json"; then
    die "internal error: $spec still holds tests that are not visible"
  fi
done

say "wrote $OUT: $count files, $tests_kept visible tests, $course_refs course references of the lab programs; no solutions/, no mistakes catalogue, no hidden tests"
