#!/bin/sh
# The humanoid (standing and walking) and the swimmer in water: each loads,
# scores the same bytes for -j 1 and -j 2, and evolves in a short run to a
# best that beats its passive body (every controller 0) on its own fitness;
# the swimmer's ghost image shows it under the water's surface.
. tests/sh/tap.sh

# The first record's controllers, each driven by 0: the passive body.
passive() {
	python3 -c '
import re, sys
line = sys.stdin.readline()
i, depth, names = line.index("(ctl ") + 5, 0, []
for j in range(i, len(line)):
    if line[j] == "(":
        if depth == 0:
            names.append(re.match(r"\(([^\s()]+)", line[j:]).group(1))
        depth += 1
    elif line[j] == ")":
        if depth == 0:
            break
        depth -= 1
print("(ind (id passive) (gen 0) (ctl %s))" % " ".join("(%s 0)" % n for n in names))
'
}
fitness() { sed -n 's/.*(fitness \([^)]*\)).*/\1/p' "$1" | head -1; }

# NAME POPULATION GENERATIONS MAXSTEPS
while read -r name pop gens steps; do
	cfg=$S/configs/$name.cfg
	q="--population=$pop --generations=$gens --maxSteps=$steps"
	"$B/gp-init" -c "$cfg" -s 3 $q --population=8 >"$T/$name.pop" 2>"$T/$name.err"
	check "$name: loads and makes individuals" test -s "$T/$name.pop" -a ! -s "$T/$name.err"
	"$B/gp-sim" -c "$cfg" $q -j 1 "$T/$name.pop" >"$T/$name.j1" 2>/dev/null
	"$B/gp-sim" -c "$cfg" $q -j 2 "$T/$name.pop" >"$T/$name.j2" 2>/dev/null
	check "$name: -j 1 and -j 2 give the same bytes" sh -c "test -s '$T/$name.j1' && cmp -s '$T/$name.j1' '$T/$name.j2'"
	passive <"$T/$name.pop" >"$T/$name.passive"
	"$B/gp-evolve" -c "$cfg" -s 1 -j 2 $q "$T/ev-$name" 2>"$T/ev-$name.err"
	best=$T/ev-$name/syntax/text/best.sx
	# The passive body scored as the best was: same generation, so same phase.
	g=$(sed -n 's/^(ind (id [^)]*) (gen \([0-9]*\)).*/\1/p' "$best")
	"$B/gp-sim" -c "$cfg" $q -s 1 -g "${g:-1}" "$T/$name.passive" >"$T/$name.passive-scored"
	"$B/gp-sim" -c "$cfg" $q -s 1 -g "${g:-1}" "$best" >"$T/$name.best-scored"
	p=$(fitness "$T/$name.passive-scored") b=$(fitness "$best")
	check "$name: the best replays its recorded fitness" test "$b" = "$(fitness "$T/$name.best-scored")"
	check "$name: a short run's best ($b) beats the passive body ($p)" \
		awk -v p="$p" -v b="$b" 'BEGIN { exit !(p != "" && b != "" && b + 0 > p + 0) }'
done <<'RUNS'
humanoid-balance 40 3 400
humanoid-walk 40 3 200
swimmer 30 3 1000
RUNS

# A joint angle of the humanoid for each the brief names: 13 bodies, 24 angles.
check "the humanoid has a head, torso, pelvis, two arms and two legs with feet" sh -c "
	for b in pelvis torso head upperarm.l forearm.l upperarm.r forearm.r thigh.l shin.l foot.l thigh.r shin.r foot.r; do
		grep -q \"(box \$b \" '$S/characters/humanoid-walk.sx' || exit 1
	done"

# Ball joints where a human has them: shoulders and hips, three angles
# each (bend, twist, sideways), controllers for all of them.
check "the humanoid's shoulders and hips are ball joints" sh -c "
	for c in humanoid-walk humanoid-balance; do
		test \$(grep -c '^  (ball \(shoulder\|hip\)\.[lr] ' '$S/characters/'\$c.sx) -eq 4 || exit 1
	done"
check "each with a controller per angle" sh -c "
	for a in shoulder.l.x shoulder.l.y shoulder.l.z hip.r.x hip.r.y hip.r.z; do grep -q \"(\$a 0)\" '$T/humanoid-balance.passive' || exit 1; done
	for a in shoulder.l.y hip.l.y; do grep -q \"(\$a 0)\" '$T/humanoid-walk.passive' || exit 1; done"

# Under water: the swimmer's trace carries the surface, and its ghost image
# is drawn on the water's tint under the translucent surface.
"$B/gp-sim" -c swimmer --maxSteps=50 --trace "$T/swim.trace" "$T/swimmer.passive" >/dev/null
check "a swimmer's trace names the water's surface" sh -c "head -1 '$T/swim.trace' | grep -q '(water 10)'"
"$B/ghost-render" -c swimmer --maxSteps=50 --size 160x90 -o "$T/swim.png" "$T/swimmer.passive" 2>"$T/render.err"
"$B/ghost-render" -c swimmer --maxSteps=50 --size 160x90 -o "$T/above.png" --camera 0,30,-20 --look 0,5,0 "$T/swimmer.passive" 2>>"$T/render.err"
check "ghost-render draws the swimmer" test -s "$T/swim.png" -a -s "$T/above.png" -a ! -s "$T/render.err"
# Land draws a sky of 236 239 243 and grey-green ground; under water the
# top corner is the water's tint (176 206 222) and the sea floor near the
# camera is seen through blue water, from below the surface and from above.
pixel() { oiiotool "$1" --cut "1x1+$2+$3" -d uint8 -o "$T/px.ppm" && od -An -tu1 "$T/px.ppm" | tr -s ' \n' '  ' | awk '{ print $(NF - 2), $(NF - 1), $NF }'; }
# (the top right corner: the label stands at the top left)
check "the background is the water's tint" test "$(pixel "$T/swim.png" 157 2)" = "176 206 222"
for img in swim above; do
	set -- $(pixel "$T/$img.png" 80 85)
	check "the sea floor is seen through water ($img the surface: $*)" test "$3" -gt $(($1 + 10))
done
done_testing
