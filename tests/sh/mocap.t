#!/bin/sh
# Motion capture targets, run as a user would: the shipped clips are what
# their scripts make, malformed clips and mappings are refused at
# file:line:col, the recorded walk's own angles played through the motors
# follow it to within hundredths of a degree (the made walk, which the body
# cannot do, only to within degrees), a short run evolves toward it (its
# mean joint-angle error reported in degrees), runs keep the clip, and
# traces and images show its skeleton.
. tests/sh/tap.sh
cfg=$S/configs/biped-mocap.cfg
far=$S/configs/biped-mocap-far.cfg

"$S/mocap/make-walk" >"$T/walk.bvh"
check "the shipped clip is what share/mocap/make-walk writes" cmp -s "$T/walk.bvh" "$S/mocap/walk.bvh"
"$S/mocap/record-walk" >"$T/walker-hand.bvh"
check "the shipped recording is what share/mocap/record-walk writes" cmp -s "$T/walker-hand.bvh" "$S/mocap/walker-hand.bvh"
check "a frame a step of the walker's 1000" grep -qx 'Frames: 1001' "$S/mocap/walker-hand.bvh"

# A character of the shipped body that names a clip of our own.
character() {
	sed "s|(clip ../mocap/walker-hand.bvh)|(clip $1)|" "$S/characters/biped-mocap.sx" >"$T/c.sx"
}
one='(ind (id g1.i0) (gen 1) (ctl (hip.l.x 0) (hip.l.z 0) (knee.l 0) (ankle.l 0)))'
echo "$one" >"$T/still.sx"

# Malformed clips: the clip's own file, line and column.
sed '12s/-30.0000/-3O.0000/' "$S/mocap/walk.bvh" >"$T/bad1.bvh"
character "$T/bad1.bvh"
fails_with 1 "^gp-sim: $T/bad1.bvh:12:18: expected the offset's Y, not '-3O.0000'" "a bad offset is refused at its place in the clip" \
	"$B/gp-sim" -c "$cfg" --character="$T/c.sx" "$T/still.sx"
sed '9s/Zrotation/Zrotaton/' "$S/mocap/walk.bvh" >"$T/bad2.bvh"
character "$T/bad2.bvh"
fails_with 1 "^gp-sim: $T/bad2.bvh:9:24: unknown channel 'Zrotaton'" "an unknown channel is refused at its place" \
	"$B/gp-sim" -c "$cfg" --character="$T/c.sx" "$T/still.sx"
sed '60s/ [^ ]*$//' "$S/mocap/walk.bvh" >"$T/bad3.bvh"
character "$T/bad3.bvh"
fails_with 1 "^gp-sim: $T/bad3.bvh:60:[0-9]*: frame 13 has 23 values, the hierarchy 24 channels" "a short frame line is refused" \
	"$B/gp-sim" -c "$cfg" --character="$T/c.sx" "$T/still.sx"
sed '$d' "$S/mocap/walk.bvh" >"$T/bad4.bvh"
character "$T/bad4.bvh"
fails_with 1 "^gp-sim: $T/bad4.bvh:46:9: Frames: says 151, the file has 150" "a missing frame is refused at Frames:" \
	"$B/gp-sim" -c "$cfg" --character="$T/c.sx" "$T/still.sx"
character "$T/none.bvh"
fails_with 1 "^gp-sim: $T/none.bvh" "a missing clip is named" "$B/gp-sim" -c "$cfg" --character="$T/c.sx" "$T/still.sx"

# Malformed mappings: the character file's line and column.
cp "$S/mocap/walk.bvh" "$T/walk.bvh"
character "$T/walk.bvh"
sed 's/(angle knee.l LeftLeg Xrotation -1)/(angle knee.l LeftShin Xrotation -1)/' "$T/c.sx" >"$T/m1.sx"
fails_with 1 "^gp-sim: $T/m1.sx:[0-9]*:[0-9]*: the clip $T/walk.bvh has no joint 'LeftShin'" "a joint the clip lacks is refused" \
	"$B/gp-sim" -c "$cfg" --character="$T/m1.sx" "$T/still.sx"
sed 's/(angle knee.l LeftLeg Xrotation -1)/(angle knee.l LeftLeg Xposition -1)/' "$T/c.sx" >"$T/m2.sx"
fails_with 1 "^gp-sim: $T/m2.sx:[0-9]*:[0-9]*: joint LeftLeg of the clip has no channel 'Xposition'" "a channel the joint lacks is refused" \
	"$B/gp-sim" -c "$cfg" --character="$T/m2.sx" "$T/still.sx"
sed 's/(angle knee.l LeftLeg Xrotation -1)/(angle knee.x LeftLeg Xrotation -1)/' "$T/c.sx" >"$T/m3.sx"
fails_with 1 "^gp-sim: $T/m3.sx:[0-9]*:[0-9]*: unknown joint angle 'knee.x'" "an unknown joint angle is refused" \
	"$B/gp-sim" -c "$cfg" --character="$T/m3.sx" "$T/still.sx"
sed '/(mocap/,/(show 3 0 0))/d' "$T/c.sx" >"$T/m4.sx"
fails_with 1 "^gp-sim: $T/m4.sx:[0-9]*:[0-9]*: (clip-error ...) needs the character's (mocap ...)" \
	"(clip-error) without a clip is refused" "$B/gp-sim" -c "$cfg" --character="$T/m4.sx" "$T/still.sx"

# The clip's own angles through the motors, against standing still, over
# the config's 300 steps (3 s): the goal term is minus the mean joint-angle
# error in degrees (0 is the best).  The shipped clip is a walk this body did
# (record-walk), so played back it is done again, balance and all (0.0015
# degrees; 0.018 over all 1000 steps).
play='(ind (id g1.i1) (gen 1) (ctl (hip.l.x (clip hip.l.x)) (hip.l.z (clip hip.l.z)) (knee.l (clip knee.l)) (ankle.l (clip ankle.l))))'
printf '%s\n%s\n' "$play" "$one" >"$T/two.sx"
"$B/gp-sim" -c "$cfg" -g 20 "$T/two.sx" >"$T/two-scored.sx"
angles() { sed -n "${1}s/.*(terms (angles \([^)]*\)).*/\1/p" "$2" | awk '{ printf "%.4f\n", -$1 }'; }
root() { sed -n "${1}s/.*(root \([^)]*\)).*/\1/p" "$2"; }
p=$(angles 1 "$T/two-scored.sx") s=$(angles 2 "$T/two-scored.sx") r=$(root 1 "$T/two-scored.sx")
echo "# the recorded walk played through the motors: mean joint-angle error $p degrees, root penalty $r; standing still $s"
check "the recorded walk played back follows it within 0.01 degrees on the mean" awk -v p="$p" 'BEGIN { exit !(p > 0 && p < 0.01) }'
check "its pelvis keeps to the clip's path (penalty $r < 0.02, 0.01 from it)" awk -v r="$r" 'BEGIN { exit !(r >= 0 && r < 0.02) }'
check "standing still is degrees off ($s)" awk -v s="$s" 'BEGIN { exit !(s > 5) }'
"$B/gp-sim" -c "$cfg" -g 20 --Clip=0 "$T/two.sx" >"$T/two-off.sx"
check "switching the clip node off changes no score" cmp -s "$T/two-scored.sx" "$T/two-off.sx"

# The made walk (make-walk) is not one the body can do: it never sways the
# pelvis over the stance foot and drags the swing toe, so played back the
# body drifts from it and the error's floor is degrees, not hundredths.
character "$S/mocap/walk.bvh"
"$B/gp-sim" -c "$cfg" -g 20 --character="$T/c.sx" "$T/two.sx" >"$T/made-scored.sx"
m=$(angles 1 "$T/made-scored.sx") ms=$(angles 2 "$T/made-scored.sx")
echo "# the made walk played through the motors: $m degrees; standing still $ms"
check "the made walk played back follows it within 2.5 degrees on the mean" awk -v p="$m" 'BEGIN { exit !(p > 0 && p < 2.5) }'
check "and within 35 % of standing still's error" awk -v p="$m" -v s="$ms" 'BEGIN { exit !(p < 0.35 * s) }'
check "a hundred times the recorded walk's" awk -v p="$p" -v m="$m" 'BEGIN { exit !(m > 100 * p) }'

# The motion recorded as a clip of the same hierarchy (gp-sim --bvh), and
# a character that names the recording follows it.
"$B/gp-sim" -c "$cfg" -g 20 --bvh "$T/own.bvh" "$T/two.sx" >/dev/null
check "gp-sim --bvh records a frame a step and the start" grep -qx 'Frames: 301' "$T/own.bvh"
check "at the step size" grep -qx 'Frame Time: 0.01' "$T/own.bvh"
check "in the clip's hierarchy" test "$(grep -c 'JOINT\|End Site' "$T/own.bvh")" -eq "$(grep -c 'JOINT\|End Site' "$S/mocap/walker-hand.bvh")"
character "$T/own.bvh"
"$B/gp-sim" -c "$cfg" -g 20 --character="$T/c.sx" "$T/two.sx" >"$T/own-scored.sx"
o=$(angles 1 "$T/own-scored.sx")
echo "# the clip played back, recorded, and that recording played back: $o degrees"
check "a character naming the recording follows it within 0.01 degrees" awk -v o="$o" 'BEGIN { exit !(o > 0 && o < 0.01) }'
fails_with 1 "^gp-sim: --bvh needs a character with a (mocap ...) clip" "--bvh without a clip is refused" \
	"$B/gp-sim" -c "$S/configs/biped-walk-servo.cfg" --bvh "$T/none.bvh" "$T/still.sx"

# Deterministic for any -j.
"$B/gp-init" -c "$cfg" -s 4 --population=12 --maxSteps=150 >"$T/pop.sx"
"$B/gp-sim" -c "$cfg" -j 1 --maxSteps=150 "$T/pop.sx" >"$T/j1.sx"
"$B/gp-sim" -c "$cfg" -j 2 --maxSteps=150 "$T/pop.sx" >"$T/j2.sx"
check "scores are byte-identical with -j 1 and -j 2" cmp -s "$T/j1.sx" "$T/j2.sx"

# A short run toward the clip.
"$B/gp-evolve" -c "$cfg" -s 2 -j 2 --population=40 --generations=4 --maxSteps=200 "$T/run" 2>"$T/run.err"
check "a short run toward the clip completes" test -s "$T/run/syntax/text/best.sx"
"$B/gp-sim" -c "$cfg" -g 4 --generations=4 --maxSteps=200 "$T/two.sx" >"$T/two-200.sx"
e=$(angles 1 "$T/run/syntax/text/best.sx") s200=$(angles 2 "$T/two-200.sx") p200=$(angles 1 "$T/two-200.sx")
echo "# evolved (40 x 4, 200 steps): mean joint-angle error $e degrees; standing still $s200; the clip played back $p200"
check "the evolved match beats standing still on the joint angles" awk -v e="$e" -v s="$s200" 'BEGIN { exit !(e > 0 && e < s) }'
check "the run keeps its own copy of the clip" cmp -s "$T/run/raw/text/walker-hand.bvh" "$S/mocap/walker-hand.bvh"
check "its character names the copy" grep -q '(clip walker-hand.bvh)' "$T/run/raw/text/character.sx"
check "its character is otherwise the shipped one" sh -c \
	"sed 's|(clip walker-hand.bvh)|(clip ../mocap/walker-hand.bvh)|' '$T/run/raw/text/character.sx' | cmp -s - '$S/characters/biped-mocap.sx'"

# Varied from the match: a run on biped-mocap-far starts from its records.
"$B/gp-evolve" -c "$far" -s 3 -j 2 --population=20 --generations=2 --maxSteps=150 \
	--samples "$T/run/syntax/text/best.sx" "$T/far" 2>"$T/far.err"
check "gp-evolve --samples varies the matched walk on biped-mocap-far" test -s "$T/far/syntax/text/best.sx"

# The shipped evolved records (share/mocap/README) replay to their fitness.
fit() { sed -n 's/.*(fitness \([^)]*\)).*/\1/p' "$1"; }
"$B/gp-sim" -c "$cfg" -s 1 -g 5 --generations=40 "$S/mocap/match-clip.sx" >"$T/match-clip.sx"
check "match-clip.sx replays to its fitness" test "$(fit "$T/match-clip.sx")" = "$(fit "$S/mocap/match-clip.sx")"
mc=$(angles 1 "$T/match-clip.sx")
check "evolved with the clip's angles as building blocks, it follows the clip within 0.01 degrees ($mc)" \
	awk -v e="$mc" 'BEGIN { exit !(e > 0 && e < 0.01) }'
"$B/gp-sim" -c "$cfg" -s 1 -g 40 --generations=40 "$S/mocap/match.sx" >"$T/match.sx"
check "match.sx replays to its fitness" test "$(fit "$T/match.sx")" = "$(fit "$S/mocap/match.sx")"
m0=$(angles 1 "$T/match.sx")
check "evolved without them, 3.20 degrees off ($m0), nearer than standing straight" \
	awk -v e="$m0" -v s="$s" 'BEGIN { exit !(e > 3.19 && e < 3.21 && e < s) }'
"$B/gp-sim" -c "$far" -s 1 -g 2 "$S/mocap/far.sx" >"$T/far.sx"
check "far.sx replays to its fitness" test "$(fit "$T/far.sx")" = "$(fit "$S/mocap/far.sx")"
"$B/gp-sim" -c "$far" -s 1 -g 2 "$S/mocap/match-clip.sx" >"$T/far-match.sx"
check "and varied from the match it goes further than the match ($(fit "$T/far.sx") > $(fit "$T/far-match.sx"))" \
	awk -v a="$(fit "$T/far.sx")" -v b="$(fit "$T/far-match.sx")" 'BEGIN { exit !(a > b) }'

# The clip's skeleton beside the character in traces and pictures.
"$B/gp-sim" -c "$cfg" -g 20 --maxSteps=100 --trace "$T/play.trace" "$T/two.sx" >/dev/null
check "the trace carries the clip's bones" grep -q '(clip:LeftLeg box ' "$T/play.trace"
check "every frame poses them" test "$(grep -c '(clip:RightFoot ' "$T/play.trace")" -eq 101
x=$(sed -n '2s/.*(clip:LeftLeg \([^ ]*\) .*/\1/p' "$T/play.trace")
check "the figure stands beside the character, 3 to its left ($x)" awk -v x="$x" 'BEGIN { exit !(x > 3.69 && x < 3.71) }'
"$B/ghost-render" -c "$cfg" -g 20 --maxSteps=100 --ghosts 3 --size 320x180 -o "$T/play.png" "$T/two.sx" 2>"$T/render.err"
greens=$(oiiotool --dumpdata "$T/play.png" | awk '/Pixel/ { r = $4; g = $5; b = $6; if (g > r + 40 && g > b + 20) n++ } END { print n + 0 }')
check "ghost-render draws the clip's figure in its own colour ($greens pixels)" test "$greens" -ge 50
"$B/ghost-render" -c "$S/configs/biped-walk-servo.cfg" -g 20 --maxSteps=100 --ghosts 3 --size 320x180 -o "$T/plain.png" "$T/still.sx" 2>/dev/null
plain=$(oiiotool --dumpdata "$T/plain.png" | awk '/Pixel/ { r = $4; g = $5; b = $6; if (g > r + 40 && g > b + 20) n++ } END { print n + 0 }')
check "a character without a clip has no such figure" test "$plain" -eq 0

done_testing
