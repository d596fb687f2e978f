#!/usr/bin/env bash
# watch_test.sh ROOT GRADER WORK: runs ./mclab's watch_loop on a copy of lab 1's solution for two
# gradings. The first must pass; with no change for three seconds no second grading may start;
# after a save that breaks the file the second grading must report the build failure.
set -euo pipefail
root=$1 grader=$2 work=$3
rm -rf "$work" && mkdir -p "$work/submission"
cp "$root/solutions/01_integrate/integrate.cpp" "$work/submission/"
log=$work/watch.log

fail() {
  echo "FAIL: $*"
  echo "--- watch output ---"
  cat "$log"
  exit 1
}
totals() { grep -c '^Total' "$log" || true; }
wait_for_totals() { # N SECONDS
  local waited=0
  while [ "$(totals)" -lt "$1" ]; do
    kill -0 "$pid" 2>/dev/null || break
    sleep 1
    waited=$((waited + 1))
    [ "$waited" -lt "$2" ] || fail "no grading number $1 within $2 s"
  done
}

# Sourcing ./mclab defines its functions and runs nothing.
# shellcheck source=/dev/null
. "$root/mclab"
MCLAB_WATCH_ROUNDS=2 watch_loop "$work/submission" "$grader" --submission "$work/submission" \
  --lab 1 --test integrate_unbiased --trust-submission >"$log" 2>&1 &
pid=$!
trap 'kill "$pid" 2>/dev/null || true' EXIT

wait_for_totals 1 200
grep -q 'PASS  01_integrate/integrate_unbiased' "$log" || fail "the first grading did not pass"
grep -q 'watching' "$log" || fail "no line saying what is watched"
sleep 3
[ "$(totals)" -eq 1 ] || fail "graded again with no file changed"

echo 'int unfinished(' >>"$work/submission/integrate.cpp"
wait_for_totals 2 200
wait "$pid" || fail "watch_loop exited with $?"
trap - EXIT
grep -q 'integrate.cpp changed' "$log" || fail "the change was not named"
grep -q 'BUILD FAILED' "$log" || fail "the second grading did not see the broken file"
echo "watch: graded, waited, graded again after the save"
