#!/bin/sh
# Node kinds of the user's (gp-nodes(7)): defined nodes in a quartic run and
# through every tool, the example plug-in built from its README, loaded and
# scoring a physics character, and broken plug-ins refused.
. tests/sh/tap.sh
Q=$S/configs/quartic-cube.cfg

# A defined cube solves the quartic.
"$B/gp-evolve" -c "$Q" -s 3 "$T/cube" 2>/dev/null
best=$(head -n 1 "$T/cube/syntax/text/final.sx")
check "the quartic with a defined cube is solved (20 hits)" sh -c "printf '%s\n' '$best' | grep -q '(hits 20)'"
check "the solution uses the defined node" sh -c "printf '%s\n' '$best' | grep -q '(cube '"
check "the run keeps its own copy of the definitions" sh -c "ls '$T/cube/raw/text/'nodes-*.sx"
check "the run's config names the copy" grep -q '^nodes nodes-[0-9a-f]*\.sx$' "$T/cube/raw/text/config.cfg"

# Records with defined nodes through gp-sim, gp-select and gp-breed.
"$B/gp-init" -c "$Q" -s 4 --population=120 >"$T/p.sx"
check "generation 1 has defined nodes" grep -q '(cube ' "$T/p.sx"
"$B/gp-sim" -c "$Q" -j 1 "$T/p.sx" >"$T/s1.sx"
"$B/gp-sim" -c "$Q" -j 2 "$T/p.sx" >"$T/s2.sx"
check "gp-sim -j 1 and -j 2 give the same bytes" cmp -s "$T/s1.sx" "$T/s2.sx"
sed -e 's/ (fitness [^)]*) (terms (error [^)]*) (hits [0-9]*)) (steps [0-9]*)//' -e 's/ (failed 1)//' "$T/s1.sx" >"$T/unscored.sx"
check "gp-sim changes nothing but the scores" cmp -s "$T/p.sx" "$T/unscored.sx"
"$B/gp-select" -c "$Q" --best 30 "$T/s1.sx" >"$T/best.sx"
check "gp-select passes records with defined nodes unchanged" sh -c "grep -vxF -f '$T/s1.sx' '$T/best.sx' | wc -l | grep -qx 0"
"$B/gp-select" -c "$Q" -g 1 --population=120 "$T/s1.sx" | "$B/gp-breed" -c "$Q" -g 1 --population=120 >"$T/next.sx"
check "gp-breed writes a whole generation" test "$(wc -l <"$T/next.sx")" -eq 120
check "children keep defined nodes" grep -q '(cube ' "$T/next.sx"
grep '(op copy)' "$T/next.sx" | head -n 5 | while read -r line; do
	ctl=$(printf '%s\n' "$line" | sed 's/.*(ctl /(ctl /')
	grep -qF -- "$ctl" "$T/s1.sx" || echo bad
done >"$T/copies"
check "copied children carry their parents' trees unchanged" test ! -s "$T/copies"
"$B/gp-sim" -c "$Q" -j 2 "$T/next.sx" >"$T/n2.sx" && "$B/gp-sim" -c "$Q" "$T/next.sx" >"$T/n1.sx"
check "bred records score the same for -j 1 and -j 2" cmp -s "$T/n1.sx" "$T/n2.sx"

# Errors: a definition's place, an unknown switch, a record naming no kind.
printf '(node f (args x) (* x x))\n(node g (args y)\n  (+ y (h y)))\n(node h (args z) (g z))\n' >"$T/cyc.sx"
printf 'character quartic\nnodes cyc.sx\n' >"$T/cyc.cfg"
fails_with 1 "cyc.sx:4:19: cyclic definitions: g -> h -> g" "a cyclic definition is refused at its place" "$B/gp-init" -c "$T/cyc.cfg"
printf 'character quartic\nnodes %s\ncubbe 0\n' "$S/nodes/shaping.sx" >"$T/sw.cfg"
fails_with 1 "sw.cfg:3:1: unknown key 'cubbe'" "a switch for no node is an unknown key" "$B/gp-init" -c "$T/sw.cfg"
fails_with 1 "sw.cfg:3:1: unknown key 'cubbe'" "--print-config checks it too" "$B/gp-init" -c "$T/sw.cfg" --print-config
echo '(ind (id a) (gen 1) (ctl (f (cube x))))' >"$T/cube-rec.sx"
fails_with 1 "unknown node 'cube'" "a record with a defined node needs the definitions" "$B/gp-sim" -c "$S/configs/quartic.cfg" "$T/cube-rec.sx"

# The example plug-in, built as its README says.
build=$(sed -n 's/^    \(cc -shared .*\)$/\1/p' "$S/plugins/README")
check "the README gives one build command" test -n "$build"
(cd "$S/.." && eval "$build -o '$T/waves.so'") 2>"$T/cc.err"
check "the example plug-in builds from the README's instructions" test -s "$T/waves.so"
C=$T/waves.cfg
sed "s|^plugins .*|plugins $T/waves.so|" "$S/configs/creature-waves.cfg" >"$C"
"$B/gp-init" -c "$C" -s 2 --population=24 >"$T/w.sx"
check "generation 1 uses the plug-in's nodes" grep -q '(wave \|(softsign ' "$T/w.sx"
"$B/gp-sim" -c "$C" -j 1 --maxSteps=150 "$T/w.sx" >"$T/w1.sx"
"$B/gp-sim" -c "$C" -j 2 --maxSteps=150 "$T/w.sx" >"$T/w2.sx"
check "a physics character scores with the plug-in" test "$(grep -c '(fitness ' "$T/w1.sx")" -eq 24
check "plug-in scores: -j 1 and -j 2 give the same bytes" cmp -s "$T/w1.sx" "$T/w2.sx"
echo '(ind (id a) (gen 1) (ctl (shoulder.l.y (* 100 (wave 50))) (shoulder.l.z 20) (shoulder.r.y (* 100 (wave 50))) (shoulder.r.z 20) (elbow.l (* -60 (wave 25))) (elbow.r (* -60 (wave 25)))))' >"$T/wave-rec.sx"
"$B/gp-sim" -c "$C" --maxSteps=300 "$T/wave-rec.sx" >"$T/wr1.sx"
echo '(ind (id a) (gen 1) (ctl (shoulder.l.y 0) (shoulder.l.z 20) (shoulder.r.y 0) (shoulder.r.z 20) (elbow.l 0) (elbow.r 0)))' | "$B/gp-sim" -c "$C" --maxSteps=300 >"$T/still.sx"
check "the oscillator moves the creature" sh -c "! cmp -s '$T/wr1.sx' '$T/still.sx' && ! grep -q '(fitness -2)' '$T/wr1.sx'"

# A run copies the plug-in into itself; a resume and a replay load the copy.
"$B/gp-evolve" -c "$C" -s 2 --population=12 --generations=2 --maxSteps=80 "$T/wrun" 2>/dev/null
check "the run keeps a copy of the plug-in" sh -c "ls '$T/wrun/raw/text/'plugin-*.so"
check "the run's config names the copy" grep -q '^plugins plugin-[0-9a-f]*\.so$' "$T/wrun/raw/text/config.cfg"
"$B/gp-sim" -c "$T/wrun/raw/text/config.cfg" "$T/wrun/syntax/text/gen-002.sx" >"$T/replay.sx"
rm -f "$T/waves.so"
"$B/gp-sim" -c "$T/wrun/raw/text/config.cfg" "$T/wrun/syntax/text/gen-002.sx" >"$T/replay2.sx" 2>"$T/replay.err"
check "with the original gone, the run's copy scores the same" cmp -s "$T/replay.sx" "$T/replay2.sx"

# Broken plug-ins are refused with a message, never a crash.
P=$T/bad
mkdir -p "$P"
cat >"$P/common.h" <<'EOF'
#include "gp/node-plugin.h"
static double one(const double *a, const double *s) { (void)a; (void)s; return 1; }
EOF
plugin() {  # plugin NAME C-SOURCE
	printf '#include "common.h"\n%s\n' "$2" >"$P/$1.c"
	cc -shared -fPIC -I"$S/include" -o "$P/$1.so" "$P/$1.c" 2>>"$T/cc.err"
	printf 'character creature\nplugins %s\n' "$P/$1.so" >"$P/$1.cfg"
}
plugin abi 'static const struct gp_node_kind k[] = {{"one", 0, NULL, one}};
static const struct gp_node_plugin p = {GP_NODE_ABI + 1, 1, k};
const struct gp_node_plugin *gp_node_plugin(void) { return &p; }'
plugin clash 'static const struct gp_node_kind k[] = {{"sin", 1, NULL, one}};
static const struct gp_node_plugin p = {GP_NODE_ABI, 1, k};
const struct gp_node_plugin *gp_node_plugin(void) { return &p; }'
plugin twice 'static const struct gp_node_kind k[] = {{"one", 0, NULL, one}, {"one", 1, NULL, one}};
static const struct gp_node_plugin p = {GP_NODE_ABI, 2, k};
const struct gp_node_plugin *gp_node_plugin(void) { return &p; }'
plugin sensor 'static const char *const r[] = {"balance x", NULL};
static const struct gp_node_kind k[] = {{"lean", 0, r, one}};
static const struct gp_node_plugin p = {GP_NODE_ABI, 1, k};
const struct gp_node_plugin *gp_node_plugin(void) { return &p; }'
plugin empty 'const struct gp_node_plugin *gp_node_plugin(void) { return 0; }'
plugin none 'int not_a_plugin(void) { return 1; }'
plugin noeval 'static const struct gp_node_kind k[] = {{"one", 0, NULL, NULL}};
static const struct gp_node_plugin p = {GP_NODE_ABI, 1, k};
const struct gp_node_plugin *gp_node_plugin(void) { return &p; }'
echo 'not an object' >"$P/text.so"
printf 'character creature\nplugins %s\n' "$P/text.so" >"$P/text.cfg"
printf 'character creature\nplugins %s\n' "$P/missing.so" >"$P/missing.cfg"
fails_with 1 "missing.so: cannot load node plug-in" "a missing plug-in is refused" "$B/gp-init" -c "$P/missing.cfg"
fails_with 1 "text.so: cannot load node plug-in" "a file that is no shared object is refused" "$B/gp-sim" -c "$P/text.cfg" "$T/w.sx"
fails_with 1 "none.so: not a node plug-in" "a shared object without gp_node_plugin is refused" "$B/gp-init" -c "$P/none.cfg"
fails_with 1 "abi.so: node plug-in built for node ABI 2; this toolkit loads ABI 1" "a plug-in of another ABI is refused" "$B/gp-init" -c "$P/abi.cfg"
fails_with 1 "clash.so: node plug-in kind 'sin' clashes" "a plug-in registering a clashing name is refused" "$B/gp-init" -c "$P/clash.cfg"
fails_with 1 "twice.so: node plug-in kind 'one' is registered twice" "a plug-in registering one name twice is refused" "$B/gp-init" -c "$P/twice.cfg"
fails_with 1 "reads sensor 'balance x', which this problem has not" "a plug-in reading a sensor the character has not is refused" "$B/gp-breed" -c "$P/sensor.cfg" "$T/w.sx"
fails_with 1 "empty.so: node plug-in gave no description" "a plug-in describing nothing is refused" "$B/gp-select" -c "$P/empty.cfg" "$T/w.sx"
fails_with 1 "noeval.so: node plug-in kind 'one' has no evaluation function" "a kind without a function is refused" "$B/gp-init" -c "$P/noeval.cfg"
printf 'character creature\nplugins %s %s\n' "$T/wrun/raw/text/"plugin-*.so "$T/wrun/raw/text/"plugin-*.so >"$P/two.cfg"
fails_with 1 "node plug-in kind 'wave' clashes" "the same plug-in loaded twice clashes" "$B/gp-init" -c "$P/two.cfg"

# Automatically defined functions: each record's own bodies in (adf ...),
# through every tool, bred whole, and the same bytes for any -j.
Q=$S/configs/quartic.cfg
"$B/gp-init" -c "$Q" -s 5 --adfs=2 --population=60 >"$T/a.sx"
check "generation 1 carries two ADF bodies in every record" test "$(grep -c ' (adf (adf0 .*(adf1 ' "$T/a.sx")" -eq 60
check "its controllers call them" grep -q '(ctl (f .*(adf[01] ' "$T/a.sx"
"$B/gp-sim" -c "$Q" --adfs=2 -j 1 "$T/a.sx" >"$T/a1.sx"
"$B/gp-sim" -c "$Q" --adfs=2 -j 2 "$T/a.sx" >"$T/a2.sx"
check "ADF records: gp-sim -j 1 and -j 2 give the same bytes" cmp -s "$T/a1.sx" "$T/a2.sx"
sed -e 's/ (fitness [^)]*) (terms (error [^)]*) (hits [0-9]*)) (steps [0-9]*)//' -e 's/ (failed 1)//' "$T/a1.sx" >"$T/aun.sx"
check "gp-sim keeps the ADF bodies as they were" cmp -s "$T/a.sx" "$T/aun.sx"
"$B/gp-select" -c "$Q" --adfs=2 -g 1 --population=60 "$T/a1.sx" | "$B/gp-breed" -c "$Q" --adfs=2 -g 1 --population=60 >"$T/anext.sx"
check "children keep both ADF bodies" test "$(grep -c ' (adf (adf0 .*(adf1 ' "$T/anext.sx")" -eq 60
fails_with 1 "has no (adf ...)" "a record without ADF bodies is refused where the config asks for them" "$B/gp-sim" -c "$Q" --adfs=2 "$T/s1.sx"
"$B/gp-evolve" -c "$Q" -s 6 --adfs=1 --population=40 --generations=3 "$T/adf1" 2>/dev/null
"$B/gp-evolve" -c "$Q" -s 6 --adfs=1 --population=40 --generations=3 "$T/adf2" 2>/dev/null
check "a run with ADFs is the same bytes twice" cmp -s "$T/adf1/syntax/text/final.sx" "$T/adf2/syntax/text/final.sx"
check "its final generation has ADF bodies" grep -q ' (adf (adf0 ' "$T/adf1/syntax/text/final.sx"
W=$S/configs/biped-walk-staged.cfg
"$B/gp-init" -c "$W" -s 2 --adfs=1 --population=6 >"$T/w6.sx"
"$B/gp-sim" -c "$W" --adfs=1 --maxSteps=100 -j 1 "$T/w6.sx" >"$T/wa1.sx"
"$B/gp-sim" -c "$W" --adfs=1 --maxSteps=100 -j 2 "$T/w6.sx" >"$T/wa2.sx"
check "a physics character with ADFs scores the same for -j 1 and -j 2" sh -c "test \"\$(grep -c '(fitness ' '$T/wa1.sx')\" -eq 6 && cmp -s '$T/wa1.sx' '$T/wa2.sx'"

done_testing
