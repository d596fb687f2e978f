#!/usr/bin/env bash
# Gradescope runs this once, as root, when the autograder zip is uploaded (the zip's files are in
# /autograder/source). It installs the build packages, creates the unprivileged user that
# student code runs as, and builds the grader in Release, so that run_autograder only grades.
#
# gradescope.conf (written by tools/make-gradescope.sh) sets MCLAB_GS_PACKAGES (the Debian
# packages ./mclab installs), MCLAB_GS_USER, MCLAB_GS_LABS and MCLAB_GS_SECONDS.
set -euo pipefail

SOURCE=$(CDPATH='' cd -- "$(dirname -- "${BASH_SOURCE[0]}")" && pwd -P)
# shellcheck source=/dev/null
. "$SOURCE/gradescope.conf"
BUILD=$SOURCE/build/gradescope

if [ "$(id -u)" -eq 0 ]; then
  export DEBIAN_FRONTEND=noninteractive
  apt-get update
  # shellcheck disable=SC2086 # a list of package names
  apt-get install -y --no-install-recommends $MCLAB_GS_PACKAGES
  if ! id -u "$MCLAB_GS_USER" >/dev/null 2>&1; then
    useradd --create-home --shell /bin/bash "$MCLAB_GS_USER"
  fi
else
  echo "setup.sh: not root: installing no packages and creating no user (a local trial)"
fi

# The grader only: no Catch2 tests, no benchmarks. The probes it compiles per submission use
# this build's compiler, flags and libraries.
cmake -S "$SOURCE" -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DMCLAB_BUILD_TESTS=OFF -DMCLAB_BUILD_BENCH=OFF
cmake --build "$BUILD" --target mclab-grade mclab-gradescope-results mclab-strip-hidden

# The suite is root's: run_autograder opens only its student-facing part (common/, labs/,
# scenes/) to the grading user, who compiles and runs student code.
chmod -R go-rwx "$SOURCE"
chmod 700 "$SOURCE/run_autograder"
echo "setup.sh: built $BUILD/autograder/mclab-grade"
