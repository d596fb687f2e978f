#!/bin/sh
# The lab programs' renders through the render cache (labs/common/timed_render.h), end to end:
# a second run reuses every render and says its times are an earlier run's; a changed scene file
# re-renders exactly that scene's entries; a changed program re-renders all of its own entries
# and none of another program's; a damaged entry is rendered again, never shown.
#
#   lab_renders_reused_test.sh LAB4_PROGRAM LAB5_PROGRAM SCENES_DIR WORK_DIR
set -eu
lab4=$1 lab5=$2 scenes=$3 work=$4
fail() {
  echo "FAIL: $*"
  exit 1
}

rm -rf "$work"
mkdir -p "$work"
cp -R "$scenes" "$work/scenes"
cache=$work/out/render-cache

# run PROGRAM LAB: one --quick run into work/out/LAB; its output in work/LAB.log.
run() {
  "$1" --quick --scenes "$work/scenes" --out "$work/out/$2" >"$work/$2.log" 2>&1 ||
    fail "$1 failed: $(tail -n 3 "$work/$2.log")"
}
# The "render cache: R rendered, U reused from DIR" line's R and U.
rendered() { sed -n 's/^render cache: \([0-9]*\) rendered, [0-9]* reused from .*/\1/p' "$work/$1.log"; }
reused() { sed -n 's/^render cache: [0-9]* rendered, \([0-9]*\) reused from .*/\1/p' "$work/$1.log"; }
entries() { find "$cache" -name '*.entry' | wc -l | tr -d ' '; }

run "$lab4" 04_area_light
run "$lab5" 05_sphere_light
all4=$(rendered 04_area_light)
all5=$(rendered 05_sphere_light)
{ [ "$all4" -gt 0 ] && [ "$(reused 04_area_light)" -eq 0 ]; } || fail "a first lab 4 run rendered $all4, reused $(reused 04_area_light)"
[ "$all5" -gt 0 ] || fail "a first lab 5 run rendered nothing"
[ "$(entries)" -eq $((all4 + all5)) ] || fail "$(entries) cache entries for $all4 + $all5 renders"
grep -q ' earlier$' "$work/out/04_area_light/table.txt" && fail "a first run's table says 'earlier'"

# Nothing changed: everything reused, and the measurements say they are an earlier run's.
run "$lab4" 04_area_light
{ [ "$(rendered 04_area_light)" -eq 0 ] && [ "$(reused 04_area_light)" -eq "$all4" ]; } ||
  fail "the second run rendered $(rendered 04_area_light) and reused $(reused 04_area_light) of $all4"
runs=$(grep -c '^  lab4_.* samples .* cpu s ' "$work/04_area_light.log")
[ "$runs" -gt 0 ] || fail "no render lines in the lab 4 log"
[ "$(grep -c '^  lab4_.* cpu s .*\[reused: timed by an earlier run\]' "$work/04_area_light.log")" -eq "$runs" ] ||
  fail "not every render line of the second run says it was reused"
grep -q ' now$' "$work/out/04_area_light/table.txt" && fail "the second run's table says 'now'"
grep -q 'Equal time: [0-9.]* cpu s (timed by an earlier run, reused)' "$work/out/04_area_light/section.json" ||
  fail "the equal-time figure does not say its times are an earlier run's"
[ -s "$work/out/04_area_light/lab4_quad_light_n0016.png" ] || fail "no lab4_quad_light_n0016.png"

# One scene file changed: exactly its entries (its runs and its slides) are rendered again.
sed 's/"radiance": \[20, 18.5, 16.5\]/"radiance": [22, 18.5, 16.5]/' "$scenes/lab4_disc.json" >"$work/scenes/lab4_disc.json"
cmp -s "$scenes/lab4_disc.json" "$work/scenes/lab4_disc.json" && fail "the scene edit changed nothing"
marker=$work/marker
touch "$marker"
sleep 1
run "$lab4" 04_area_light
fresh=$(find "$cache" -name '*.entry' -newer "$marker" | sed 's|.*/||; s|-[0-9a-f]*\.entry$||' | sort)
[ -n "$fresh" ] || fail "changing lab4_disc.json re-rendered nothing"
printf '%s\n' "$fresh" | grep -v -e '^lab4_disc_' -e '^slide_lab4_disc_' && fail "entries of other scenes were rendered again (above)"
stale=$(find "$cache" -name 'lab4_disc_*.entry' ! -newer "$marker"; find "$cache" -name 'slide_lab4_disc_*.entry' ! -newer "$marker")
[ -z "$stale" ] || fail "lab4_disc entries kept from before the change: $stale"
[ "$(rendered 04_area_light)" -eq "$(printf '%s\n' "$fresh" | wc -l)" ] ||
  fail "rendered $(rendered 04_area_light), but $(printf '%s\n' "$fresh" | wc -l) entries are new"
[ "$(entries)" -eq $((all4 + all5)) ] || fail "the changed scene's old entries were not replaced"

# The program's code changed (its executable differs by a byte): all its entries are new; lab 5's
# entries, made by another program, are all reused.
cp "$lab4" "$work/lab4_changed"
printf 'x' >>"$work/lab4_changed"
run "$work/lab4_changed" 04_area_light
{ [ "$(rendered 04_area_light)" -eq "$all4" ] && [ "$(reused 04_area_light)" -eq 0 ]; } ||
  fail "the changed program rendered $(rendered 04_area_light) and reused $(reused 04_area_light) of $all4"
run "$lab5" 05_sphere_light
{ [ "$(rendered 05_sphere_light)" -eq 0 ] && [ "$(reused 05_sphere_light)" -eq "$all5" ]; } ||
  fail "lab 5 rendered $(rendered 05_sphere_light) after only lab 4 changed"

# Damaged entries: a truncated image and an altered record are each rendered again, and said so.
pfm=$(find "$cache" -name 'lab4_quad_light_n0004-*.pfm')
record=$(find "$cache" -name 'lab4_triangle_light_n0001-*.entry')
{ [ -n "$pfm" ] && [ -n "$record" ]; } || fail "the entries to damage are missing"
head -c 1000 "$pfm" >"$work/cut" && mv "$work/cut" "$pfm"
sed 's/^value cpuSeconds .*/value cpuSeconds 0.000001/' "$record" >"$work/altered" && mv "$work/altered" "$record"
run "$work/lab4_changed" 04_area_light
{ [ "$(rendered 04_area_light)" -eq 2 ] && [ "$(reused 04_area_light)" -eq $((all4 - 2)) ]; } ||
  fail "after damaging 2 entries: rendered $(rendered 04_area_light), reused $(reused 04_area_light)"
[ "$(grep -c '^note: render cache entry .* is damaged' "$work/04_area_light.log")" -eq 2 ] ||
  fail "the damaged entries were not both reported"
run "$work/lab4_changed" 04_area_light
[ "$(rendered 04_area_light)" -eq 0 ] || fail "the re-rendered entries were not stored soundly"
echo "ok: $all4 lab 4 and $all5 lab 5 entries; reuse, scene change, code change and damage checked"
