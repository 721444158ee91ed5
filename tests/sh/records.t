#!/bin/sh
# Records and configs that cannot work are refused at their line:col; no
# input depth overflows the stack.
. tests/sh/tap.sh
C=$S/configs/quartic.cfg

# deep N: a quartic record whose tree is N lists deep, (+ x (+ x ... x)).
deep() {
	awk -v d="$1" 'BEGIN { s = ""; for (i = 0; i < d; i++) s = s "(+ x "; s = s "x";
		for (i = 0; i < d; i++) s = s ")"; print "(ind (id g1.i0) (gen 1) (group 0) (ctl (f " s ")))" }'
}

# A 70,000-deep tree with a raised nodeLimit goes through every tool.
deep 70000 >"$T/deep.sx"
grep -o '(ctl .*' "$T/deep.sx" >"$T/deep.ctl"
big="--nodeLimit=1000000 --population=4"
"$B/gp-sim" -c "$C" $big "$T/deep.sx" >"$T/deep-s.sx"
check "gp-sim scores a 70,000-deep tree" grep -q '(fitness ' "$T/deep-s.sx"
check "gp-sim writes the deep tree back as it read it" \
	sh -c "grep -o '(ctl .*' '$T/deep-s.sx' | cmp -s - '$T/deep.ctl'"
"$B/gp-select" -c "$C" $big "$T/deep-s.sx" >"$T/deep-p.sx"
check "gp-select selects the deep tree" test "$(wc -l <"$T/deep-p.sx")" -eq 1
"$B/gp-breed" -c "$C" $big -s 3 "$T/deep-p.sx" >"$T/deep-c.sx"
check "gp-breed breeds the deep tree" test "$(wc -l <"$T/deep-c.sx")" -eq 4
"$B/gp-sim" -c "$C" $big "$T/deep-c.sx" >/dev/null
check "the deep children score" test $? -eq 0

# A fitness expression nested 30,000 deep: refused where it starts.
awk 'BEGIN { s = ""; for (i = 0; i < 30000; i++) s = s "(+ 1 "; s = s "1"; for (i = 0; i < 30000; i++) s = s ")";
	print "(character (box torso (size 1 1 1) (density 1) (position 0 1 0)) (controllers single body)";
	print " (fitness (goal distance " s ")))" }' >"$T/deepfit.sx"
printf 'character %s\n' "$T/deepfit.sx" >"$T/deepfit.cfg"
fails_with 1 "^gp-init: $T/deepfit.sx:2:[0-9]*: fitness expression nested more than 1000 lists deep" \
	"a fitness expression nested 30,000 deep is refused at its line:col" "$B/gp-init" -c "$T/deepfit.cfg" --population=2

# Records that do not fit the character or config: refused at line:col.
W=$S/configs/creature.cfg
"$B/gp-init" -c "$W" -s 1 --population=2 >"$T/joints.sx"
fails_with 1 "^gp-sim: $T/joints.sx:1:1: record g1.i0 has controller 'shoulder.l.y', which character 'creature-single' does not drive (its controllers: body)" \
	"a per-joint population scored with a -single config is refused" "$B/gp-sim" -c "$S/configs/creature-single.cfg" "$T/joints.sx"
sed 's/(elbow\.r /(elbow.x /' "$T/joints.sx" >"$T/unknown.sx"
fails_with 1 "^gp-sim: $T/unknown.sx:1:1: record g1.i0 has controller 'elbow.x', which character 'creature' does not drive" \
	"a record with an unknown controller is refused" "$B/gp-sim" -c "$W" "$T/unknown.sx"
one='(shoulder.l.y 1) (shoulder.l.z 1) (shoulder.r.y 1) (shoulder.r.z 1) (elbow.l 1)'
printf '(ind (id a) (gen 1) (ctl %s (elbow.r 1)))\n(ind (id b) (gen 1) (ctl %s))\n' "$one" "$one" >"$T/missing.sx"
fails_with 1 "^gp-sim: $T/missing.sx:2:1: record b has no controller 'elbow.r' for character 'creature'" \
	"a record missing a controller is refused" "$B/gp-sim" -c "$W" "$T/missing.sx"
printf '(ind (id a) (gen 1) (ctl %s (elbow.r 1) (elbow.l 2)))\n' "$one" >"$T/twice.sx"
fails_with 1 "^gp-sim: $T/twice.sx:1:[0-9]*: controller 'elbow.l' given twice" \
	"a controller given twice is refused" "$B/gp-sim" -c "$W" "$T/twice.sx"
echo '(ind (id a) (gen 1) (ctl (g (+ x x))))' >"$T/g.sx"
fails_with 1 "^gp-breed: $T/g.sx:1:1: record a has controller 'g', which character 'quartic' does not drive (its controllers: f)" \
	"a quartic record with a g controller is refused by gp-breed" "$B/gp-breed" -c "$C" "$T/g.sx"
fails_with 1 "^gp-sim: $T/g.sx:1:1: record a has controller 'g'" \
	"a quartic record with a g controller is refused by gp-sim" "$B/gp-sim" -c "$C" "$T/g.sx"
echo '(ind (id a) (gen 1)
  (id b) (ctl (f x)))' >"$T/dupid.sx"
fails_with 1 "^gp-sim: $T/dupid.sx:2:3: field (id ...) given twice (first at 1:6)" \
	"a field given twice is refused" "$B/gp-sim" -c "$C" "$T/dupid.sx"
echo '(ind (id a) (gen 1) (note 1) (ctl (f x)) (note 2))' >"$T/dupnote.sx"
fails_with 1 "^gp-sim: $T/dupnote.sx:1:42: field (note ...) given twice (first at 1:21)" \
	"an unknown field given twice is refused" "$B/gp-sim" -c "$C" "$T/dupnote.sx"
"$B/gp-init" -c "$C" -s 4 --population=6 | "$B/gp-sim" -c "$C" >"$T/six.sx"
sed -n 3p "$T/six.sx" | sed 's/(fitness [^)]*)/(fitness 99)/' >>"$T/six.sx"
fails_with 1 "^gp-select: $T/six.sx:7:1: duplicate id 'g1.i2' (also at 3:1)" \
	"two records with one id are refused by gp-select" "$B/gp-select" -c "$C" "$T/six.sx"
fails_with 1 "^gp-select: <stdin>:5:1: duplicate id 'g1.i2' (also at 1:1)" \
	"... whatever order they come in" sh -c "tac '$T/six.sx' | '$B/gp-select' -c '$C'"
echo '(ind (id a) (gen -5) (ctl (f x)))' >"$T/gen.sx"
fails_with 1 "^gp-sim: $T/gen.sx:1:18: (gen -5): generations count from 1" \
	"a negative generation is refused" "$B/gp-sim" -c "$C" "$T/gen.sx"
echo '(ind (id a) (gen 1) (group 1) (ctl (f x)))' >"$T/group.sx"
fails_with 1 "^gp-sim: $T/group.sx:1:1: record a is in (group 1), outside the one group (group 0) of this config" \
	"a group outside a single-group config is refused" "$B/gp-sim" -c "$C" "$T/group.sx"
isl="--evolutionType=multiGroup --numGroups=4"
"$B/gp-sim" -c "$C" $isl "$T/group.sx" >/dev/null
check "the same group inside four groups is read" test $? -eq 0
sed 's/(group 1)/(group 4)/' "$T/group.sx" >"$T/group4.sx"
fails_with 1 "^gp-select: $T/group4.sx:1:1: record a is in (group 4), outside the 4 groups (0 to 3) of this config" \
	"group 4 of 4 groups is refused" "$B/gp-select" -c "$C" $isl "$T/group4.sx"

# Config values that cannot work: refused at their line.
printf 'character quartic\nconstDeviation 1e308\n' >"$T/dev.cfg"
fails_with 1 "^gp-init: $T/dev.cfg:2:1: bad value '1e308' for constDeviation" \
	"constDeviation 1e308 (infinite constants) is refused at its line" "$B/gp-init" -c "$T/dev.cfg"
printf 'character quartic\ntournamentSize 9007199254740992\n' >"$T/tour.cfg"
"$B/gp-init" -c "$C" -s 1 --population=20 | "$B/gp-sim" -c "$C" >"$T/twenty.sx"
fails_with 1 "^gp-select: $T/tour.cfg:2:1: bad value '9007199254740992' for tournamentSize" \
	"a huge tournamentSize is refused at its line, not a hang" timeout 20 "$B/gp-select" -c "$T/tour.cfg" "$T/twenty.sx"
"$B/gp-select" -c "$C" -s 2 --tournamentSize=1000000 "$T/twenty.sx" >"$T/tour.sx"
check "the largest tournamentSize selects the best every time" \
	test "$(grep -o '(id [^)]*)' "$T/tour.sx" | sort -u | wc -l)" -eq 1
printf 'character quartic\nmutationFraction 0.3\npopulation 20\nrecombinationFraction 0.8\n' >"$T/sum.cfg"
fails_with 1 "^gp-init: $T/sum.cfg:4:1: recombinationFraction 0.8 and mutationFraction 0.3 sum to 1.1" \
	"fractions summing past 1 are refused at the line, before generation 2" "$B/gp-init" -c "$T/sum.cfg"
fails_with 1 "^gp-breed: $T/sum.cfg:4:1: recombinationFraction" \
	"... by every tool" "$B/gp-breed" -c "$T/sum.cfg" "$T/twenty.sx"
printf 'population 20\ncharacter /dev/zero\n' >"$T/zero.cfg"
fails_with 1 "^gp-init: $T/zero.cfg:2:1: no character '/dev/zero': not a regular file" \
	"character /dev/zero is refused at its line, not a hang" timeout 20 "$B/gp-init" -c "$T/zero.cfg"
fails_with 1 "^gp-init: /dev/zero: longer than" "a config of /dev/zero is refused, not a hang" timeout 20 "$B/gp-init" -c /dev/zero

done_testing
