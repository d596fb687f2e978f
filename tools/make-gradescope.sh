#!/usr/bin/env bash
# make-gradescope.sh [options] FILE.zip: write the Gradescope autograder (./mclab gradescope runs
# it). Gradescope's format: setup.sh and run_autograder at the zip's root; the zip's files land in
# /autograder/source. Templates: autograder/gradescope/. docs/gradescope.md says how to use it.
#
# The zip holds the whole grading suite, hidden tests and reference solutions included (students
# never see the autograder's files; the solutions are linked for the earlier labs' functions a
# lab uses, and the efficiency tests compare with them), without the tests, benchmarks and the
# catalogue of mistakes, which grading does not need.
#
# Options:
#   --lab N [N ...]   grade only these labs (one assignment per lab); default every lab
#   --seconds S       run_autograder's own limit for grading one submission (default 540: below
#                     Gradescope's default 10 minutes, so the results of a slow submission are
#                     still written)
#   --user NAME       the unprivileged user setup.sh creates and grades as (default student)
set -euo pipefail

say() { printf 'make-gradescope: %s\n' "$*"; }
die() {
  printf 'make-gradescope: %s\n' "$*" >&2
  exit 1
}
usage() {
  printf 'make-gradescope: %s\nusage: tools/make-gradescope.sh [--lab N ...] [--seconds S] [--user NAME] FILE.zip\n' "$1" >&2
  exit 2
}

ROOT=$(CDPATH='' cd -- "$(dirname -- "${BASH_SOURCE[0]}")/.." && pwd -P)
labs="" seconds=540 user=student zipfile=""
while [ $# -gt 0 ]; do
  case $1 in
  --lab)
    shift
    while [ $# -gt 0 ] && [ "${1#--}" = "$1" ] && [ "${1%.zip}" = "$1" ]; do
      case $1 in *[!0-9A-Za-z_]*) usage "bad lab '$1'" ;; esac
      labs="$labs $1"
      shift
    done
    [ -n "$labs" ] || usage "--lab needs a lab (1, 01 or 01_integrate)"
    ;;
  --seconds)
    [ $# -ge 2 ] || usage "--seconds needs a number"
    case $2 in '' | *[!0-9]*) usage "--seconds needs a whole number of seconds, got '$2'" ;; esac
    seconds=$2
    shift 2
    ;;
  --user)
    [ $# -ge 2 ] || usage "--user needs a name"
    case $2 in '' | *[!a-z0-9_-]*) usage "--user needs a user name (a-z, 0-9, _ and -), got '$2'" ;; esac
    user=$2
    shift 2
    ;;
  -*) usage "unknown option '$1'" ;;
  *)
    [ -z "$zipfile" ] || usage "one FILE.zip only"
    zipfile=$1
    shift
    ;;
  esac
done
[ -n "$zipfile" ] || usage "no FILE.zip given"
case $zipfile in *.zip) ;; *) usage "the autograder must be a .zip file, got '$zipfile'" ;; esac
case $zipfile in /*) ;; *) zipfile=$PWD/$zipfile ;; esac
mkdir -p "$(dirname "$zipfile")" || die "cannot create the folder of $zipfile"
[ -d "$ROOT/solutions" ] || die "no solutions/ in $ROOT: the autograder needs the reference solutions (this looks like a student release)"

# The Debian packages that `./mclab grade` needs, read from ./mclab itself (command_packages),
# so the two never disagree.
packages=$(bash -c '. "$1" && command_packages grade' _ "$ROOT/mclab")
[ -n "$packages" ] || die "could not read the grader's packages (command_packages grade) from $ROOT/mclab"

STAGE=$(mktemp -d "${TMPDIR:-/tmp}/mclab-gradescope.XXXXXX")
trap 'rm -rf "$STAGE"' EXIT

# What the grader's build and the probes need; git's list when this is a git tree.
LIST=$STAGE.files
if command -v git >/dev/null 2>&1 && git -C "$ROOT" rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  git -C "$ROOT" ls-files --cached --others --exclude-standard >"$LIST"
else
  (cd "$ROOT" && find . \( -name .git -o -path ./build -o -path ./out \) -prune -o -type f -print | sed 's|^\./||') >"$LIST"
fi
# Image references may be untracked data: take them from the folder itself.
(cd "$ROOT" && find autograder/references -type f 2>/dev/null) >>"$LIST"
trap 'rm -rf "$STAGE" "$LIST"' EXIT

count=0
while IFS= read -r rel; do
  case $rel in
  autograder/mistakes/* | autograder/gradescope/*) continue ;;
  CMakeLists.txt | CMakePresets.json | mclab | cmake/* | common/* | apps/* | labs/* | autograder/* | tools/* | scenes/* | solutions/* | third_party/*) ;;
  *) continue ;;
  esac
  [ -f "$ROOT/$rel" ] || continue
  [ -e "$STAGE/$rel" ] && continue
  mkdir -p "$STAGE/$(dirname -- "$rel")"
  cp -p "$ROOT/$rel" "$STAGE/$rel"
  count=$((count + 1))
done <"$LIST"
cp -p "$ROOT/autograder/gradescope/setup.sh" "$ROOT/autograder/gradescope/run_autograder" "$STAGE/"
chmod 755 "$STAGE/setup.sh" "$STAGE/run_autograder"
cat >"$STAGE/gradescope.conf" <<EOF
# Written by tools/make-gradescope.sh; read by setup.sh and run_autograder.
MCLAB_GS_PACKAGES="$packages"
MCLAB_GS_USER="$user"
MCLAB_GS_LABS="${labs# }"
MCLAB_GS_SECONDS=$seconds
EOF

rm -f "$zipfile"
# CMake writes zip archives (libarchive), so no zip program is needed; CMake is there anyway.
# shellcheck disable=SC2046 # the top-level names hold no spaces
(cd "$STAGE" && cmake -E tar cf "$zipfile" --format=zip $(ls -A)) || die "cmake -E tar could not write $zipfile"
say "wrote $zipfile ($count suite files; labs:${labs:- all}; limit $seconds s; user $user)"
say "upload it as the assignment's autograder (Configure Autograder > Zip file upload); docs/gradescope.md"
