# TAP helpers for the shell tests (POSIX sh, sourced from the repo root).
n=0
failures=0
ok() {
	n=$((n + 1))
	echo "ok $n - $*"
}
not_ok() {
	n=$((n + 1))
	failures=$((failures + 1))
	echo "not ok $n - $*"
}
# check DESCRIPTION COMMAND...: ok when the command succeeds.
check() {
	_d=$1
	shift
	if "$@" >/dev/null 2>&1; then ok "$_d"; else not_ok "$_d"; fi
}
# fails_with STATUS PATTERN DESCRIPTION COMMAND...: the command exits with
# STATUS and its stderr matches the grep pattern.
fails_with() {
	_st=$1 _pat=$2 _d=$3
	shift 3
	"$@" >"$T/out" 2>"$T/err"
	_got=$?
	if [ "$_got" -eq "$_st" ] && grep -q -- "$_pat" "$T/err"; then
		ok "$_d"
	else
		not_ok "$_d (status $_got, stderr: $(head -c 300 "$T/err"))"
	fi
}
done_testing() {
	echo "1..$n"
	[ "$failures" -eq 0 ]
}
T=$(mktemp -d "${TMPDIR:-/tmp}/gp-test.XXXXXX") || exit 1
trap 'rm -rf "$T"' EXIT
B=$(pwd)/bin
S=$(pwd)/share
