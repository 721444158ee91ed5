#!/bin/sh
# A full disk: a 2 MB tmpfs as the data root.  A batch that cannot store
# its tool binaries starts no run and says what is missing; given room, it
# completes; a run whose disk fills stops with a message and resumes to the
# bytes of an uninterrupted run.
. tests/sh/tap.sh
C=$S/configs/quartic.cfg
small="--population=30 --generations=3"
root=$T/root
mkdir "$root"
if ! mount -t tmpfs -o size=2m gp-test "$root" 2>"$T/mount.err"; then
	# Without mount (not root, or in a container without CAP_SYS_ADMIN) a
	# file-size limit is what fills up: writes past 1 MB fail.
	echo "# SKIP the 2 MB tmpfs: mount refused ($(head -c 200 "$T/mount.err")); a 1 MB file-size limit instead"
	GP_DATA_ROOT=$root sh -c 'ulimit -f 2048; exec "$0" "$@"' "$B/gp-batch" -c "$C" -n 1 $small \
		lab:disk:evolution:quartic 2>"$T/err"
	st=$?
	check "a batch whose binaries cannot be written fails (status $st)" test "$st" -ne 0
	check "and starts no run" test -z "$(ls -d "$root"/lab/disk/evolution/quartic/batch-001/run-* 2>/dev/null)"
	done_testing
	exit
fi
trap 'umount "$root" 2>/dev/null; rm -rf "$T"' EXIT
export GP_DATA_ROOT="$root"
b=$root/lab/disk/evolution/quartic/batch-001

"$B/gp-batch" -c "$C" -n 2 $small lab:disk:evolution:quartic 2>"$T/err"
st=$?
check "a batch on a full disk exits 1 (got $st)" test "$st" -eq 1
check "and names the binaries missing" grep -q "gp-batch: the batch is not set up: .*program/binary lacks.* ghost-render" "$T/err"
check "and why" grep -q "No space left on device" "$T/err"
check "no run was started" test -z "$(ls -d "$b"/run-* 2>/dev/null)"
check "no run.cfg marks the data run complete" test ! -e "$b/data/config/text/run.cfg"
short=
for f in "$b"/data/program/binary/*; do
	[ -f "$f" ] || continue
	# Each is the stored copy named by its own SHA-256: whole.
	[ "$f" -ef "$root/.binaries/$(sha256sum <"$f" | cut -c 1-64)" ] || short="$short ${f##*/}"
done
check "every binary the batch holds is whole (bad:$short)" test -z "$short"
check "no half-written copy is left in the store" test -z "$(ls -A "$root/.binaries" | grep -v '^[0-9a-f]\{64\}$' | grep -v '^lock$')"

# With room, the same command completes the set-up and runs the batch.
mount -o remount,size=32m "$root"
"$B/gp-batch" lab:disk:evolution:quartic.batch-001 2>"$T/err2"
st=$?
check "given room, the batch completes (status $st: $(head -c 200 "$T/err2"))" test "$st" -eq 0
check "both runs finished" test -s "$b/run-001/syntax/text/final.sx" -a -s "$b/run-002/syntax/text/final.sx"
bad=
while read -r sum t; do
	[ "$(sha256sum <"$b/data/program/binary/$t" | cut -c 1-64)" = "$sum" ] || bad="$bad $t"
	[ "$b/data/program/binary/$t" -ef "$root/.binaries/$sum" ] || bad="$bad $t(not linked)"
done <"$b/data/config/text/binaries.txt"
check "the batch's binaries are the stored ones (bad:$bad)" test -z "$bad"
ntools=$(awk -F'"' '/^batch_tools=/ { print split($2, t, " ") }' "$S/sh/gp-common.sh")
check "every batch tool listed ($ntools)" test "$(wc -l <"$b/data/config/text/binaries.txt")" -eq "$ntools"
check "the stored gp-sim runs" "$b/data/program/binary/gp-sim" --version
GP_DATA_ROOT=$T/ref "$B/gp-batch" -c "$C" -n 2 $small lab:disk:evolution:quartic 2>/dev/null
check "same bytes as a batch on a roomy disk" cmp -s "$b/run-002/statistics/text/penalty.txt" \
	"$T/ref/lab/disk/evolution/quartic/batch-001/run-002/statistics/text/penalty.txt"
check "no stray file" test -z "$(find "$b" -name 'failed.*' -o -name '.new*' -o -name 'run-*.err')"

# A second batch costs its results: the binaries are links to the store.
"$B/gp-batch" -c "$C" -n 1 $small lab:disk:evolution:quartic 2>/dev/null
check "a second batch shares every binary" test "$(ls "$root/.binaries" | grep -c '^[0-9a-f]\{64\}$')" -eq "$ntools"
check "its gp-sim is the first batch's" test "$b/data/program/binary/gp-sim" -ef \
	"$root/lab/disk/evolution/quartic/batch-002/data/program/binary/gp-sim"
strip_size=$(wc -c <"$b/data/program/binary/gp-sim")
check "the stored gp-sim is stripped ($strip_size of $(wc -c <"$B/gp-sim") bytes)" test "$strip_size" -lt "$(wc -c <"$B/gp-sim")"

# A run whose disk fills mid-way stops with a message, and resumes.
"$B/gp-evolve" -c "$C" -s 3 --population=200 --generations=6 --until 2 lab:disk:evolution:quartic.batch-009:run-001 2>/dev/null
dd if=/dev/zero of="$root/filler" bs=64k 2>/dev/null
"$B/gp-evolve" lab:disk:evolution:quartic.batch-009:run-001 2>"$T/err3"
st=$?
check "gp-evolve on a full disk exits 1 (got $st)" test "$st" -eq 1
check "and says what it could not write" grep -q "gp-evolve: .*\(cannot \(re\)\{0,1\}write\|cannot recover\|failed\)" "$T/err3"
rm -f "$root/filler"
"$B/gp-evolve" lab:disk:evolution:quartic.batch-009:run-001 2>/dev/null
check "with room again it completes" test $? -eq 0
"$B/gp-evolve" -c "$C" -s 3 --population=200 --generations=6 "$T/ref-run" 2>/dev/null
r=$root/lab/disk/evolution/quartic/batch-009/run-001
same=yes
for f in syntax/text/population.sx syntax/text/final.sx statistics/text/penalty.txt statistics/text/table.txt; do
	cmp -s "$T/ref-run/$f" "$r/$f" || same="no ($f)"
done
check "and ends with the bytes of an uninterrupted run: $same" test "$same" = yes

done_testing
