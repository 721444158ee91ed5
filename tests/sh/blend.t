#!/bin/sh
# Blends of a walker and a balancer, run as a user would: gp-blend makes one,
# gp-sim scores it, gp-init/gp-breed/gp-evolve evolve against blends and
# ghost-render colours the body by the controller set that drives it.
. tests/sh/tap.sh
cfg=$S/configs/biped-balance-blend.cfg
W=$S/blends/walker.sx
L=$S/blends/balancer.sx
BL=$B/gp-blend
short=--maxSteps=300

check "--version names the toolkit" sh -c "'$BL' --version | grep -qx 'gp-blend (gp toolkit) $(cat VERSION)'"
check "--help prints the usage" sh -c "'$BL' --help | grep -q '^usage: gp-blend'"
fails_with 2 "two files" "one file is bad usage" "$BL" -c "$cfg" "$W"
fails_with 2 "not a set name" "a set name with a colon is bad usage" "$BL" -c "$cfg" --stable-name a:b "$W" "$L"
fails_with 2 "different names" "two sets of one name are bad usage" "$BL" -c "$cfg" --unstable-name walk "$W" "$L"
fails_with 1 "^gp-blend: $T/none.sx" "a missing file is named" "$BL" -c "$cfg" "$T/none.sx" "$L"
printf '(ind (id g1.i0) (ctl (knee.l (+ 1\n' >"$T/cut.sx"
fails_with 1 "^gp-blend: $T/cut.sx:[0-9]*:[0-9]*: " "a bad record is reported at its line and column" "$BL" -c "$cfg" "$W" "$T/cut.sx"
printf '(ind (id g1.i0) (ctl (knee.l 1)))\n' >"$T/one.sx"
fails_with 1 "^gp-blend: $T/one.sx:1:1: record g1.i0 has no controller 'hip.l.x'" "a record lacking a controller is refused" \
	"$BL" -c "$cfg" "$W" "$T/one.sx"
fails_with 1 "blend already" "a blend is not blended again" "$BL" -c "$cfg" "$S/blends/walk-balance.sx" "$L"
: >"$T/empty.sx"
fails_with 1 "no records" "an empty file is refused" "$BL" -c "$cfg" "$W" "$T/empty.sx"

"$BL" -c "$cfg" "$W" "$L" >"$T/wb.sx"
check "the blend is one line" test "$(wc -l <"$T/wb.sx")" -eq 1
check "the shipped blend is gp-blend's of the shipped pair" cmp -s "$T/wb.sx" "$S/blends/walk-balance.sx"
check "it names its sets, stable first" grep -q '(blend walk balance)' "$T/wb.sx"
check "eight walk controllers" test "$(grep -o '(walk:[a-z.]* ' "$T/wb.sx" | sort -u | wc -l)" -eq 8
check "eight balance controllers" test "$(grep -o '(balance:[a-z.]* ' "$T/wb.sx" | sort -u | wc -l)" -eq 8
"$BL" -c "$cfg" --stable-name calm --unstable-name rescue "$W" "$L" >"$T/named.sx"
check "--stable-name and --unstable-name name the sets" sh -c "grep -q '(blend calm rescue)' '$T/named.sx' && grep -q '(rescue:knee.l ' '$T/named.sx'"

# Scoring and replaying.
"$B/gp-sim" -c "$cfg" -g 20 "$T/wb.sx" >"$T/s1.sx"
"$B/gp-sim" -c "$cfg" -g 20 "$T/wb.sx" >"$T/s2.sx"
check "gp-sim scores a blend" grep -q '(fitness ' "$T/s1.sx"
check "a blend scores byte-identically twice" cmp -s "$T/s1.sx" "$T/s2.sx"
grep -o '(fitness [^)]*)' "$T/s1.sx" >"$T/f1"
"$B/gp-sim" -c "$cfg" -g 20 "$T/named.sx" | grep -o '(fitness [^)]*)' >"$T/f2"
check "other set names score the same" cmp -s "$T/f1" "$T/f2"
"$B/ghost-render" -c "$cfg" -g 20 --size 64x36 -o "$T/wb.png" "$T/s1.sx" 2>"$T/err"
check "ghost-render replays the blend's recorded fitness" test ! -s "$T/err"

# The shipped blend does better than either of its sets alone on the blend
# character (the band suits the walker's lean): the balancer delays the
# fall after the push.
fit() { "$B/gp-sim" -c "$cfg" -g 20 "$1" | sed -n 's/.*(fitness \([^)]*\)).*/\1/p'; }
fb=$(fit "$S/blends/walk-balance.sx") fw=$(fit "$W") fl=$(fit "$L")
check "the shipped blend beats the walker and the balancer alone ($fb, $fw, $fl)" \
	awk -v b="$fb" -v w="$fw" -v l="$fl" 'BEGIN { exit !(b > w && b > l) }'

# A balancer's random pushes come from the run seed.
rcfg=$S/configs/biped-balance-random.cfg
for seed in 1 1 2; do "$B/gp-sim" -c "$rcfg" -s $seed -g 5 "$L" | grep -o '(fitness [^)]*)'; done >"$T/seeds"
check "the same seed gives the same pushes" test "$(sed -n 1p "$T/seeds")" = "$(sed -n 2p "$T/seeds")"
check "another seed gives other pushes" test "$(sed -n 1p "$T/seeds")" != "$(sed -n 3p "$T/seeds")"

# Evolving against blends: samples, a bred generation, gp-evolve.
"$B/gp-init" -c "$cfg" --population=8 --samples "$T/wb.sx" >"$T/pop.sx"
check "gp-init from blend samples writes blends" test "$(grep -c '(walk:knee.l .*(balance:knee.l ' "$T/pop.sx")" -eq 8
"$B/gp-sim" -c "$cfg" $short -g 1 -j 1 "$T/pop.sx" >"$T/j1.sx"
"$B/gp-sim" -c "$cfg" $short -g 1 -j 2 "$T/pop.sx" >"$T/j2.sx"
check "blends score the same with -j 1 and -j 2" cmp -s "$T/j1.sx" "$T/j2.sx"
"$B/gp-select" -c "$cfg" --population=8 -g 1 "$T/j1.sx" >"$T/parents.sx" &&
	"$B/gp-breed" -c "$cfg" --population=8 -g 1 "$T/parents.sx" >"$T/children.sx"
check "gp-breed keeps both sets in every child" test "$(grep -c '(walk:ankle.r .*(balance:ankle.r ' "$T/children.sx")" -eq 8
"$B/gp-sim" -c "$cfg" $short -g 2 "$T/children.sx" >"$T/g2.sx"
check "the children score" test "$(grep -c '(fitness ' "$T/g2.sx")" -eq 8
"$B/gp-evolve" -c "$cfg" -s 3 -j 2 --population=6 --generations=2 --maxSteps=100 "$T/run" 2>"$T/err"
check "gp-evolve evolves blends on the blend character" \
	sh -c "test \"\$(grep -c '(walk:hip.l.x .*(balance:hip.l.x ' '$T/run/syntax/text/final.sx')\" -ge 1"

# A blend that collapses: both sets hold every joint slack, so the biped
# falls, the balancer takes over and the body changes colour.
joints="hip.l.x hip.l.z hip.r.x hip.r.z knee.l knee.r ankle.l ankle.r"
slack() { printf '(ind (id %s) (ctl' "$1"; for j in $joints; do printf ' (%s %s)' "$j" "$2"; done; printf '))\n'; }
slack g1.i0 0 >"$T/slack-walk.sx"
slack g1.i1 -5 >"$T/slack-balance.sx"
"$BL" -c "$cfg" "$T/slack-walk.sx" "$T/slack-balance.sx" >"$T/fall.sx"
"$B/gp-sim" -c "$cfg" -g 1 --trace "$T/fall.trace" "$T/fall.sx" >/dev/null
check "the trace shows the walker driving" grep -q '(driver 0)' "$T/fall.trace"
check "the trace shows the balancer driving" grep -q '(driver 1)' "$T/fall.trace"
check "the trace shows the torques mixed" grep -q '(blend 0\.[0-9]*)' "$T/fall.trace"
# Stills evenly in time, a dozen or so (the default spaces them by distance,
# and the walker's part of a fall barely moves), no label over the colours.
"$B/ghost-render" -c "$cfg" -g 1 --every 30 --size 320x200 --no-ground --no-labels -o "$T/fall.png" "$T/fall.sx"
# colours FILE: the counts of orange (walker) and blue (balancer) pixels.
colours() {
	oiiotool --dumpdata "$1" | awk '/Pixel/ { r = $4; g = $5; b = $6; if (r > b + 40 && r > g) o++; else if (b > r + 40) u++ }
		END { print o + 0, u + 0 }'
}
set -- $(colours "$T/fall.png")
check "the ghosts show the walker's colour" test "$1" -ge 20
check "the ghosts show the balancer's colour" test "$2" -ge 20
"$B/ghost-render" -c "$cfg" -g 1 --ghosts 8 --size 320x200 --no-ground --no-labels -o "$T/walk.png" "$T/slack-walk.sx"
set -- $(colours "$T/walk.png")
check "a plain record is drawn in one colour" test "$1" -ge 20 -a "$2" -eq 0

# biped-stride, the walking census's biped, pushed: the balance study
# (150 for 3 steps standing) and the goal of the thesis's 7.1.1 (walk 10 or
# more, upright after pushes of 100 from four directions in 3 of 4 tests).
# lines FILE EXPECTED NAME ARGS...: gp-sim --gait --tests ARGS gives EXPECTED.
lines() {
	l_file=$1 l_want=$2 l_name=$3
	shift 3
	"$B/gp-sim" --gait --tests "$@" >"$T/$l_file"
	printf '%s\n' "$l_want" >"$T/$l_file.want"
	check "$l_name" cmp -s "$T/$l_file" "$T/$l_file.want"
}
head='id test fitness steps upright min_height min_up rear drift steps_1 steps_2 lcp walks'
lines bal-stride.txt "$head
g15.i98 front 3.9798693807217327 1000 yes 6.475 0.974 -0.417 0.088 0 0 0 no
g15.i98 back 3.9798693807217327 1000 yes 6.466 0.984 -0.179 0.028 0 0 0 no
g15.i98 left 3.9798693807217327 1000 yes 6.486 0.981 -0.016 -0.043 0 0 0 no
g15.i98 right 3.9798693807217327 1000 yes 6.488 0.980 -0.078 0.074 0 0 0 no" \
	"balancer-stride.sx replays its test lines: upright after all four pushes of 150" \
	-c "$S/configs/biped-stride-balance.cfg" -s 1 --generations=15 "$S/blends/balancer-stride.sx"
pcfg=$S/configs/biped-stride-push.cfg
lines walk-push.txt "$head
hand.push2 front 6.252551856470661 1000 yes 6.320 0.832 9.151 -0.388 5 4 0 no
hand.push2 back 6.252551856470661 1000 yes 6.236 0.757 9.679 -1.418 6 5 0 no
hand.push2 left 6.252551856470661 1000 yes 6.317 0.810 10.150 -1.692 8 7 0 yes
hand.push2 right 6.252551856470661 283 no 6.128 0.625 0.920 0.686 0 1 0 no" \
	"walk-balance-stride.sx replays its pushed test lines on biped-stride-push" \
	-c "$pcfg" "$S/blends/walk-balance-stride.sx"
"$B/gp-sim" -c "$S/configs/biped-stride.cfg" --gait "$S/blends/walk-balance-stride.sx" >"$T/walk-unpushed.txt"
check "walk-balance-stride.sx unpushed is a walker by the census" \
	grep -qx 'hand.push2 10.442324186108472 1000 yes 6.322 0.824 10.195 0.859 8 7 0 yes' "$T/walk-unpushed.txt"
"$B/gp-sim" -c "$pcfg" --gait --tests "$S/blends/walker-stride-hand.sx" >"$T/hand-push.txt"
check "walker-stride-hand.sx, tuned unpushed, is upright in none of the pushed tests" \
	awk 'NR > 1 && $5 == "yes" { u++ } END { exit !(NR == 5 && u == 0) }' "$T/hand-push.txt"
bcfg=$S/configs/biped-stride-blend.cfg
"$BL" -c "$bcfg" "$S/blends/walk-balance-stride.sx" "$S/blends/balancer-stride.sx" >"$T/stride-blend.sx"
check "the shipped stride blend is gp-blend's of the pushed walker and balancer-stride.sx" \
	cmp -s "$T/stride-blend.sx" "$S/blends/walk-balance-stride-blend.sx"
lines blend-push.txt "$head
g0.i0 front 10.264568519091853 1000 yes 6.322 0.873 9.663 0.255 7 6 0 no
g0.i0 back 10.264568519091853 1000 yes 6.318 0.654 10.599 0.238 7 6 0 yes
g0.i0 left 10.264568519091853 1000 yes 6.327 0.861 10.279 1.425 8 7 0 yes
g0.i0 right 10.264568519091853 1000 yes 6.322 0.811 10.860 -0.574 8 7 0 yes" \
	"walk-balance-stride-blend.sx replays its test lines: upright in 4 and walking in 3 of 4 pushed tests" \
	-c "$bcfg" "$S/blends/walk-balance-stride-blend.sx"
check "the blend walks in at least 3 of 4 pushed tests" \
	awk 'NR > 1 && $5 == "yes" && $8 >= 10 && $13 == "yes" { w++ } END { exit !(w >= 3) }' "$T/blend-push.txt"

lines evolved-push.txt "$head
g10.i12 front 12.586011096715763 1000 yes 6.298 0.856 12.477 0.049 8 8 0 yes
g10.i12 back 12.586011096715763 1000 yes 6.314 0.673 13.528 -0.804 8 8 0 yes
g10.i12 left 12.586011096715763 1000 yes 6.310 0.849 13.474 1.238 8 8 0 yes
g10.i12 right 12.586011096715763 1000 yes 6.318 0.851 13.613 1.368 8 8 0 yes" \
	"walk-balance-stride-evolved.sx replays its test lines: upright and walking after all four pushes" \
	-c "$bcfg" -s 1 --generations=10 "$S/blends/walk-balance-stride-evolved.sx"
check "the evolved blend walks 12 or more in every pushed test" \
	awk 'NR > 1 && $5 == "yes" && $8 >= 12 && $13 == "yes" { w++ } END { exit !(w == 4) }' "$T/evolved-push.txt"

# bench/tune-walker.py scores a try over the pushed tests of several seeds.
tw=bench/tune-walker.py
fails_with 2 "unknown option --nope" "tune-walker: an unknown option is bad usage" python3 "$tw" --nope a b 1 1
fails_with 2 "whole numbers separated by commas" "tune-walker: --seeds wants numbers" python3 "$tw" --seeds 1,x a b 1 1
python3 "$tw" --tests --seeds 1,2 "$S/blends/walk-balance-stride.tmpl" "$pcfg" 0 1 >"$T/tw0.sx" 2>"$T/tw0.err"
check "tune-walker --tests --seeds sums over 8 test lines" grep -q '^start [0-9.]* [0-9]/8 upright, [0-9] walk$' "$T/tw0.err"
python3 "$tw" --tests --seeds 1,2 --walks "$S/blends/walk-balance-stride.tmpl" "$pcfg" 0 1 2>"$T/tw1.err" >/dev/null
check "--walks adds 5 for each walking line" awk -v a="$(cut -d' ' -f2 "$T/tw0.err")" -v b="$(cut -d' ' -f2 "$T/tw1.err")" \
	-v w="$(sed 's/.*, \([0-9]*\) walk$/\1/' "$T/tw0.err")" 'BEGIN { exit !(w > 0 && b - a > 5 * w - 0.01 && b - a < 5 * w + 0.01) }'

done_testing
