#!/bin/sh
# ghost-render and gp-plot, run as a user would: images, sequences, data-root
# addresses, replay checks and plots.
. tests/sh/tap.sh
F=tests/fixtures/render
G=$B/ghost-render

# size FILE: "WxH" of an image, read back through OpenImageIO.
size() { iinfo "$1" 2>/dev/null | sed -n 's/.* \([0-9]*\) x  *\([0-9]*\),.*/\1x\2/p'; }

check "--version names the toolkit" sh -c "'$G' --version | grep -qx 'ghost-render (gp toolkit) $(cat VERSION)'"
check "--help prints the usage" sh -c "'$G' --help | grep -q '^usage: ghost-render'"
fails_with 2 "not both" "--every with --spacing is bad usage" "$G" --trace "$F/slide.trace" --every 2 --spacing 1 -o "$T/x.png"
fails_with 2 "unknown option" "an unknown option is bad usage" "$G" --nope
fails_with 2 "WxH" "a bad --size is bad usage" "$G" --trace "$F/slide.trace" --size 10by4 -o "$T/x.png"
fails_with 2 "no output" "a trace with no -o is bad usage" "$G" --trace "$F/slide.trace"
printf '(trace (id a) (bodies (b box 1 1)))\n' >"$T/bad.trace"
fails_with 1 "^ghost-render: $T/bad.trace:1:[0-9]*: " "a malformed trace is reported at its line and column" \
	"$G" --trace "$T/bad.trace" -o "$T/x.png"
check "a malformed trace leaves no output" test ! -e "$T/x.png"

"$G" --trace "$F/creature.trace" --size 320x180 -o "$T/a.png" 2>"$T/err"
check "--trace writes an image of the given size" test "$(size "$T/a.png")" = 320x180
check "nothing on stderr when not a terminal and no -v" test ! -s "$T/err"
"$G" --trace "$F/creature.trace" --size 320x180 -o "$T/b.png"
check "same trace, same image bytes" cmp -s "$T/a.png" "$T/b.png"
"$G" --trace "$F/creature.trace" --size 320x180 --ghosts 2 -o "$T/c.png"
"$G" --trace "$F/creature.trace" --size 320x180 --ghosts 5 -o "$T/d.png"
check "fewer ghosts, another image" sh -c "! cmp -s '$T/d.png' '$T/c.png'"
"$G" --trace "$F/creature.trace" --size 320x180 --no-labels -o "$T/n.png"
check "--no-labels, another image" sh -c "! cmp -s '$T/a.png' '$T/n.png'"
check "the image carries the id" sh -c "iinfo -v '$T/a.png' | grep -q 'gp:id: \"g7.i3\"'"
check "the image carries the fitness" sh -c "iinfo -v '$T/a.png' | grep -q 'gp:fitness: \"3.25\"'"
check "the image names the software" sh -c "iinfo -v '$T/a.png' | grep -q 'Software: \"ghost-render (gp toolkit) $(cat VERSION)\"'"
"$G" --trace "$F/creature.trace" --size 160x90 -o "$T/a.tif"
check "the extension picks the format" sh -c "iinfo '$T/a.tif' | grep -q tiff"
"$G" -v --trace "$F/creature.trace" --size 64x36 -o "$T/v.png" 2>"$T/err"
check "-v reports what was written" grep -q "wrote $T/v.png" "$T/err"

"$G" --trace "$F/creature.trace" --obj "$T/obj"
check "--obj writes one file per frame" test "$(ls "$T/obj" | grep -c '^frame-[0-9]*\.obj$')" -eq 60
check "each OBJ holds the six bodies" test "$(grep -c '^o ' "$T/obj/frame-0030.obj")" -eq 6
check "boxes are 8 vertices each" sh -c "awk '/^o /{o=\$2} /^v /{n[o]++} END{exit n[\"torso\"]!=8}' '$T/obj/frame-0001.obj'"
"$G" --trace "$F/slide.trace" --size 64x48 --every 5 --frames "$T/frames"
check "--frames with --every writes every fifth frame" test "$(ls "$T/frames" | grep -c '^frame-[0-9]*\.png$')" -eq 3
check "frame images have the size" test "$(size "$T/frames/frame-0002.png")" = 64x48

# A run in a data root of its own, scored by the real physics.
R=$T/root
export GP_DATA_ROOT="$R"
run=$R/job/seq/evolution/creature/batch-001/run-001
mkdir -p "$run/syntax/text" "$run/raw/text" "$run/statistics/text"
cfg=$S/configs/creature.cfg
small="--population=4 --generations=2 --maxSteps=150"
"$B/gp-init" -c "$cfg" -s 5 $small --print-config >"$run/raw/text/config.cfg"
echo 5 >"$run/raw/text/seed.txt"
"$B/gp-init" -c "$run/raw/text/config.cfg" >"$T/pop.sx"
"$B/gp-sim" -c "$run/raw/text/config.cfg" -g 1 "$T/pop.sx" >"$T/scored1.sx"
"$B/gp-select" -c "$run/raw/text/config.cfg" -g 1 --best 4 "$T/scored1.sx" >"$run/syntax/text/gen-001.sx"
"$B/gp-sim" -c "$run/raw/text/config.cfg" -g 2 "$T/pop.sx" >"$T/scored2.sx"
"$B/gp-select" -c "$run/raw/text/config.cfg" -g 2 --best 4 "$T/scored2.sx" >"$run/syntax/text/gen-002.sx"
best=$(sed -n '1s/^(ind (id \([^)]*\)).*/\1/p' "$run/syntax/text/gen-002.sx")

"$G" --size 160x90 job:seq:evolution:creature.batch-001:run-001 2>"$T/err"
vis=$R/job/seq/visualisation/creature/batch-001/run-001/ghost/png
check "a run address renders to the run's visualisation address" test -f "$vis/$best.png"
check "the replay of the run's best matches its recorded fitness" test ! -s "$T/err"
check "the image carries the run's seed" sh -c "iinfo -v '$vis/$best.png' | grep -q 'gp:seed: \"5\"'"
"$G" --size 160x90 -o "$T/dir.png" "$run" 2>"$T/err"
check "a run directory renders the same best individual" cmp -s "$T/dir.png" "$vis/$best.png"
"$G" --size 160x90 -o job:seq:visualisation:creature.batch-001:run-001:still:tif "$run"
check "-o takes an address whose format names the extension" test -f "$R/job/seq/visualisation/creature/batch-001/run-001/still/tif/$best.tif"
"$G" --size 300x200 --grid 2x2 job:seq:evolution:creature.batch-001:run-001 2>"$T/err"
check "--grid draws the best of the last generation in one image" test "$(size "$vis/grid-gen-002.png")" = 300x200
check "--grid replays each of the four as gp-sim scored it" sh -c "! grep -q differs '$T/err'"
check "a grid with a motion for every cell warns of nothing" test ! -s "$T/err"
"$G" --size 300x300 --grid 3x3 -o "$T/grid9.png" job:seq:evolution:creature.batch-001:run-001 2>"$T/err"
check "--grid says when it has fewer individuals than cells" \
	grep -q "^ghost-render: warning: .*gen-002.sx has 4 individuals for the 3x3 grid's 9 cells; 5 left empty" "$T/err"
check "and still draws the grid" test "$(size "$T/grid9.png")" = 300x300
fails_with 1 "names a batch, not a run" "a batch address is not a run" "$G" job:seq:evolution:creature.batch-001
fails_with 2 'cannot leave the data root' "an address cannot climb out of the root (a usage error)" "$G" 'job:..:evolution:creature.batch-001:run-001'

head -n 1 "$run/syntax/text/gen-002.sx" >"$T/one.sx"
"$B/gp-sim" -c "$run/raw/text/config.cfg" -g 2 --trace "$T/one.trace" "$T/one.sx" >/dev/null
"$G" --size 160x90 --trace "$T/one.trace" -o "$T/traced.png"
check "the replay draws the very motion gp-sim traced" sh -c "oiiotool '$T/traced.png' '$vis/$best.png' --diff | grep -q PASS"

"$G" --maxSteps=40 --force --size 64x36 -o "$T/short.png" "$run" 2>"$T/err"
check "a --KEY=VALUE override reaches the run's own config" grep -q "warning: $best: replayed fitness" "$T/err"

head -n 1 "$run/syntax/text/gen-002.sx" | sed 's/(fitness [^)]*)/(fitness 123.5)/' >"$T/edited.sx"
fails_with 1 "$best: replayed fitness .* differs from recorded fitness 123.5" "a replay mismatch exits 1, naming both fitnesses" \
	"$G" -c "$run/raw/text/config.cfg" -g 2 --size 64x36 -o "$T/e.png" "$T/edited.sx"
check "and draws nothing" test ! -e "$T/e.png"
"$G" -c "$run/raw/text/config.cfg" -g 2 --force --size 64x36 -o "$T/e.png" "$T/edited.sx" 2>"$T/err"
check "with --force the mismatch is a warning" grep -q "warning: $best: replayed fitness .* differs from recorded fitness 123.5" "$T/err"
check "and the mismatching individual is drawn" test -f "$T/e.png"
"$G" -c "$run/raw/text/config.cfg" -s 5 -g 2 --size 64x36 -o "$T/o.png" - <"$T/one.sx" 2>"$T/err"
check "a record on standard input replays without a warning" test ! -s "$T/err"

# The checked ground stays checked under the motion whatever the view: a
# pushed, falling biped once lost its checks to the plain ground behind them.
"$B/gp-sim" -c "$S/configs/biped-balance-blend.cfg" -g 20 --trace "$T/fall.trace" "$S/blends/walk-balance.sx" >/dev/null
"$G" --trace "$T/fall.trace" --test 1 --size 320x180 -o "$T/fall.png"
oiiotool "$T/fall.png" --cut 120x40+0+140 -o "$T/fall-ground.ppm"
python3 - "$T/fall-ground.ppm" <<'PY'
import sys
data = open(sys.argv[1], "rb").read()
# Binary PPM: magic, width, height, maxval, then RGB bytes.
fields = data.split(None, 4)
pixels = fields[4]
colours = {tuple(pixels[i:i + 3]) for i in range(0, len(pixels) - 2, 3)}
lum = sorted(sum(c) for c in colours)
sys.exit(0 if lum[-1] - lum[0] > 20 else 1)
PY
check "the ground under a falling biped shows its checks" test $? -eq 0

# Plots.
P=$B/gp-plot
check "gp-plot --version" sh -c "'$P' --version | grep -qx 'gp-plot (gp toolkit) $(cat VERSION)'"
for r in 1 2; do
	d=$R/job/seq/evolution/creature/batch-002/run-00$r/statistics/text
	mkdir -p "$d"
	printf 'Gen\tMax.distance\tAv.distance\tMax.fitness\tAv.fitness\tCount\tFailed\n' >"$d/table.txt"
	for g in 1 2 3 4 5; do printf '%d\t%d\t%d\t%d\t%d\t10\t0\n' "$g" $((g * r)) "$g" $((g * g)) "$g" >>"$d/table.txt"; done
done
"$P" --size 400x300 -o "$T/plot.png" job:seq:evolution:creature.batch-002
check "gp-plot of a batch writes a PNG of the given size" test "$(size "$T/plot.png")" = 400x300
"$P" -t distance job:seq:evolution:creature.batch-002:run-001
check "gp-plot of a run address writes to its plot:png address" \
	test "$(size "$R/job/seq/visualisation/creature/batch-002/run-001/plot/png/distance.png")" = 800x500
"$P" -t distance -t fitness --size 300x500 -o "$T/two.png" "$R/job/seq/evolution/creature/batch-002/run-002"
check "two terms from a run directory" test "$(size "$T/two.png")" = 300x500
fails_with 1 "no term 'speed'" "an unknown term is named" "$P" -t speed -o "$T/p.png" job:seq:evolution:creature.batch-002
fails_with 2 "no output" "a batch without -o is bad usage" "$P" job:seq:evolution:creature.batch-002
fails_with 1 "neither a run" "a directory without tables is refused" "$P" -o "$T/p.png" "$T"
"$P" -t fitness -o job:seq:visualisation:creature.batch-002:run-001:plot:png job:seq:evolution:creature.batch-002
check "gp-plot -o takes a visualisation address" test -s "$R/job/seq/visualisation/creature/batch-002/run-001/plot/png/fitness.png"
check "gp-plot --help" sh -c "'$P' --help | grep -q '^usage: gp-plot'"
check "gp-plot runs under dash" dash "$P" --size 200x100 -o "$T/dash.png" job:seq:evolution:creature.batch-002

# A record of generation 0 (written by hand or by gp-blend) replays as
# gp-sim scored it, in its own generation: the same phi and pushes.
"$B/gp-sim" -c biped-stride-blend --maxSteps=300 share/blends/walk-balance-stride-blend.sx >"$T/gen0.sx" 2>/dev/null
"$G" -c biped-stride-blend --maxSteps=300 --size 160x120 -o "$T/gen0.png" "$T/gen0.sx" 2>"$T/gen0.err"
check "a generation-0 record replays with its scored fitness" sh -c "test -s '$T/gen0.png' && test ! -s '$T/gen0.err'"

done_testing
