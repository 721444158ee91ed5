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
big="--nodeLimit=1000000 --population=4"
"$B/gp-sim" -c "$C" $big "$T/deep.sx" >"$T/deep-s.sx"
check "gp-sim scores a 70,000-deep tree" grep -q '(fitness ' "$T/deep-s.sx"
check "gp-sim writes the deep tree back as it read it" \
	sh -c "sed 's/ (fitness [^)]*) (terms (error [^)]*) (hits [^)]*)) (steps [^)]*)//' '$T/deep-s.sx' | cmp -s - '$T/deep.sx'"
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

done_testing
