# Shared by gp-evolve and gp-batch (POSIX sh, sourced).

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

# own_nodes CFG DIR: copies the node files and plug-ins a resolved config
# names (gp-nodes(7)) into DIR, each under a name made of its content
# (nodes-SUM.sx; plugin-SUM.so, stripped of its debugging symbols), and
# prints CFG naming the copies relatively, so a resume or a replay loads
# the same definitions and the same code whatever becomes of the originals.
own_nodes() {
	_nodes= _plugins=
	for _f in $(awk '$1 == "nodes" { $1 = ""; v = $0 } END { print v }' "$1"); do
		[ -f "$_f" ] || die "no node file $_f"
		_s=$(sha256sum <"$_f" | cut -c1-16) || die "cannot read $_f"
		cp "$_f" "$2/nodes-$_s.sx" || die "cannot copy $_f into $2"
		_nodes="$_nodes nodes-$_s.sx"
	done
	for _f in $(awk '$1 == "plugins" { $1 = ""; v = $0 } END { print v }' "$1"); do
		[ -f "$_f" ] || die "no node plug-in $_f"
		strip --strip-debug -o "$2/plugin.tmp" "$_f" 2>/dev/null || cp "$_f" "$2/plugin.tmp" ||
			die "cannot copy $_f into $2"
		_s=$(sha256sum <"$2/plugin.tmp" | cut -c1-16) || die "cannot read $2/plugin.tmp"
		mv -f "$2/plugin.tmp" "$2/plugin-$_s.so" || die "cannot copy $_f into $2"
		_plugins="$_plugins plugin-$_s.so"
	done
	awk -v nodes="${_nodes# }" -v plugins="${_plugins# }" '
		$1 == "nodes" { print "nodes " nodes; next }
		$1 == "plugins" { print "plugins " plugins; next }
		{ print }' "$1" || die "cannot rewrite $1"
}

# data_root: the data root directory; without HOME (cron, bare CI
# runners) the account's home directory from the password database.
data_root() {
	if [ -n "${GP_DATA_ROOT:-}" ]; then
		printf '%s\n' "$GP_DATA_ROOT"
	else
		printf '%s/gp-data\n' "${HOME:-$(getent passwd "$(id -u)" | cut -d: -f6)}"
	fi
}

# address_path ADDRESS: the directory an address names
# (Job:Sequence:Category:Character.Batch:Run ...), refusing bad levels.
address_path() {
	_a=$1
	case $_a in
	*..*|*/*) die "address \"$_a\": levels are plain words (letters, digits, - and _)" ;;
	esac
	# Character.Batch is two levels: the first '.' in level four splits them.
	_p=$(printf '%s\n' "$_a" | awk -F: '{
		out = ""
		for (i = 1; i <= NF; i++) {
			if (i == 4 && index($i, ".")) { split($i, cb, "."); out = out "/" cb[1] "/" substr($i, length(cb[1]) + 2) }
			else out = out "/" $i
		}
		print substr(out, 2)
	}')
	_n=0
	_old_ifs=$IFS
	IFS=/
	for _l in $_p; do
		_n=$((_n + 1))
		case $_l in
		""|*[!A-Za-z0-9_-]*) IFS=$_old_ifs; die "address \"$_a\": level $_n (\"$_l\") is not a plain word" ;;
		esac
	done
	IFS=$_old_ifs
	[ "$_n" -le 8 ] || die "address \"$_a\": more than eight levels"
	printf '%s/%s\n' "$(data_root)" "$_p"
}

# is_address ARG: true when ARG is a pipeline address rather than a path.
is_address() {
	case $1 in
	*/*) return 1 ;;
	*:*) return 0 ;;
	esac
	return 1
}

# progress MESSAGE: on stderr when it is a terminal or with -v.
progress() {
	if [ "$verbose" = 1 ] || [ -t 2 ]; then
		printf '%s: %s\n' "$tool" "$*" >&2
	fi
}
