# Shared by gp-evolve, gp-batch and gp-plot (POSIX sh, sourced).  Needs
# $tool (the name messages begin with) and $bindir (where gp-address is).

# say MESSAGE: "TOOL: MESSAGE" on stderr, control characters (from a bad
# argument) shown as \xNN so they cannot drive the terminal.
say() {
	printf '%s: %s\n' "$tool" "$*" | awk '
		BEGIN { for (i = 1; i < 32; i++) hex[sprintf("%c", i)] = sprintf("\\x%02x", i); hex[sprintf("%c", 127)] = "\\x7f" }
		{ out = ""; for (i = 1; i <= length($0); i++) { c = substr($0, i, 1); out = out (c in hex ? hex[c] : c) }; print out }' >&2
}

# die MESSAGE: prints "TOOL: MESSAGE" on stderr and exits 1.
die() {
	say "$*"
	exit 1
}

# usage_error MESSAGE: prints the message and the usage, exits 2.
usage_error() {
	say "$*"
	usage >&2
	exit 2
}

# gp_address ARG...: runs gp-address(1), which reads addresses and the run
# layout for every tool; its refusal is said as this tool's own, with the
# usage for a malformed address (exit 2), and ends the caller with its status.
gp_address() {
	_out=$("$bindir/gp-address" "$@" 2>&1) && { printf '%s\n' "$_out"; return 0; }
	_st=$?
	_msg=$(printf '%s\n' "$_out" | sed -n '1s/^gp-address: //p')
	[ "$_st" -eq 2 ] && usage_error "${_msg:-$_out}"
	die "${_msg:-$_out}"
}

# data_root: the data root directory ($GP_DATA_ROOT, else $HOME/gp-data).
data_root() { gp_address --root; }

# address_path ADDRESS: the directory an address names, resolved and kept
# inside the data root (a symbolic link leading out is refused).
address_path() { gp_address -- "$1"; }

# confined_path PATH: PATH made absolute, resolved and refused when a
# symbolic link leads it out of the data root.
confined_path() { gp_address -p -- "$1"; }

# run_layout RUN: sets text, stats and raw to the run's directories of
# records, statistics and raw files (gp-address --layout).
run_layout() {
	_layout=$(gp_address --layout -- "$1") || exit $?
	text=$(printf '%s\n' "$_layout" | sed -n 's/^syntax //p')
	stats=$(printf '%s\n' "$_layout" | sed -n 's/^statistics //p')
	raw=$(printf '%s\n' "$_layout" | sed -n 's/^raw //p')
}

# is_address ARG: true when ARG is a pipeline address rather than a path.
is_address() {
	case $1 in
	*/*) return 1 ;;
	*:*) return 0 ;;
	esac
	return 1
}

# shell_quote WORD: WORD in single quotes, safe to paste into a script or
# to keep in a list for `eval "set -- $list"`.
shell_quote() {
	printf "'%s'" "$(printf '%s' "$1" | sed "s/'/'\\\\''/g")"
}

# progress MESSAGE: on stderr when it is a terminal or with -v.
progress() {
	if [ "$verbose" = 1 ] || [ -t 2 ]; then
		printf '%s: %s\n' "$tool" "$*" >&2
	fi
}
