#!/usr/bin/env bash
# bvh_detail_includes.sh ROOT WORK: labs and the autograder see the BVH's API (mc/bvh.h) alone.
# Its internals, mc/bvh_detail.h and the reference walk mc/bvh_reference.h, may be included only
# by the BVH's own source, Scene's queries, the BVH's tests and the benchmarks; as no other
# header includes them, nothing else gets them indirectly. Checks ROOT, then checks that the
# check fails on a copy of a lab file that includes the detail header.
set -euo pipefail
root=$1 work=$2

# Prints each source file under $1 (build folders left out) that includes a BVH internal header
# without being allowed to.
offenders() {
  (cd "$1" && grep -rlE '#include "mc/bvh_(detail|reference)\.h"' --include='*.h' \
    --include='*.cpp' --exclude-dir=build --exclude-dir=out --exclude-dir=.git . || true) |
    sed 's|^\./||' | grep -vxE 'common/mc/bvh\.cpp|common/mc/scene\.cpp|common/mc/bvh_reference\.h|common/mc/test_bvh[a-z_]*\.cpp|bench/[a-z_]+\.cpp' ||
    true
}

found=$(offenders "$root")
if [ -n "$found" ]; then
  echo "FAIL: these files include mc/bvh_detail.h or mc/bvh_reference.h (labs see mc/bvh.h only):"
  printf '  %s\n' "$found"
  exit 1
fi

# The check must see an offender: a lab file that includes the detail header.
rm -rf "$work" && mkdir -p "$work/labs/04_area_light"
printf '#include "mc/bvh_detail.h"\n' >"$work/labs/04_area_light/area_light.cpp"
if [ "$(offenders "$work")" != "labs/04_area_light/area_light.cpp" ]; then
  echo "FAIL: the check missed a lab file that includes mc/bvh_detail.h"
  exit 1
fi
echo "OK: only the BVH's source, scene.cpp, its tests and the benchmarks include its internals"
