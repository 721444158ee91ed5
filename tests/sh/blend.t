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

done_testing
