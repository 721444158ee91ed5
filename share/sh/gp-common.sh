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

# own_nodes CFG DIR: copies the node files and plug-ins a resolved config
# names (gp-nodes(7)) into DIR, each under a name made of its content
# (nodes-SUM.sx; plugin-SUM.so, stripped of its debugging symbols), and
# the records its initSeed names (seed-SUM.sx), and
# prints CFG naming the copies relatively, so a resume or a replay loads
# the same definitions, code and seed records whatever becomes of the
# originals.
own_nodes() {
	_nodes= _plugins= _seed=
	# The value is the rest of the line (a path may hold spaces).
	_f=$(sed -n 's/^initSeed[[:space:]][[:space:]]*//p' "$1" | tail -n 1) || die "cannot read $1"
	if [ -n "$_f" ]; then
		[ -f "$_f" ] || die "no seed records $_f"
		_s=$(sha256sum <"$_f" | cut -c1-16) || die "cannot read $_f"
		cp "$_f" "$2/seed-$_s.sx" || die "cannot copy $_f into $2"
		_seed=seed-$_s.sx
	fi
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
	awk -v nodes="${_nodes# }" -v plugins="${_plugins# }" -v seed="$_seed" '
		$1 == "nodes" { print "nodes " nodes; next }
		$1 == "initSeed" && seed != "" { print "initSeed " seed; next }
		$1 == "plugins" { print "plugins " plugins; next }
		{ print }' "$1" || die "cannot rewrite $1"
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

# quote_word WORD: sets quoted to WORD in single quotes, safe to paste
# into a script or to keep in a list for `eval "set -- $list"` (each ' as
# '\''), by the shell alone.
quote_word() {
	_w=$1 quoted=
	while :; do
		case $_w in
		*\'*) quoted="$quoted${_w%%\'*}'\\''" _w=${_w#*\'} ;;
		*) quoted="'$quoted$_w'"; return 0 ;;
		esac
	done
}

# shell_quote WORD: prints WORD as quote_word makes it.
shell_quote() {
	quote_word "$1"
	printf '%s' "$quoted"
}

# progress MESSAGE: on stderr when it is a terminal or with -v.
progress() {
	if [ "$verbose" = 1 ] || [ -t 2 ]; then
		printf '%s: %s\n' "$tool" "$*" >&2
	fi
}

# take_lock FD FILE WHAT [SECONDS]: an exclusive flock(1) on FILE through
# descriptor FD, kept open and so held until this process and the children
# that inherit it are gone: the kernel releases it however they end, so a
# lock is never stale.  FILE holds the holder's pid, for messages: a live
# holder refuses WHAT at once as in use; one that is gone (killed a moment
# ago, its children not yet ended) is given a second to let go, the pid
# read again meanwhile (a new holder may not have written it yet).  With
# SECONDS, wait that long for any holder.
take_lock() {
	eval "exec $1>>\"\$2\"" 2>/dev/null || die "cannot open the lock file $2"
	if [ -n "${4:-}" ]; then
		flock -w "$4" "$1" || die "$3 is in use"
	else
		# A pid that changes while we wait is another holder that came
		# (and may have gone again between two looks): in use, too.
		_i=0 _first=
		while ! flock -n "$1"; do
			_owner=$(head -c 20 "$2" 2>/dev/null | tr -cd 0-9)
			[ "$_i" -eq 0 ] && _first=$_owner
			{ [ -n "$_owner" ] && alive "$_owner"; } || [ "$_owner" != "$_first" ] || [ "$_i" -ge 20 ] &&
				die "$3 is in use by ${_owner:+process $_owner}${_owner:-another process}"
			_i=$((_i + 1))
			sleep 0.05
		done
		if [ "$_i" -gt 0 ]; then
			_owner=$(head -c 20 "$2" 2>/dev/null | tr -cd 0-9)
			[ "$_owner" = "$_first" ] || die "$3 is in use by ${_owner:+process $_owner}${_owner:-another process}"
		fi
	fi
	# The holder's pid, for the messages only; a full disk may refuse it.
	printf '%s\n' $$ 2>/dev/null >"$2" || :
}

# alive PID: true while PID runs (a zombie has ended: it is only not yet
# reaped).
alive() {
	if [ -r /proc/self/stat ]; then
		_s=$(sed 's/.*) //' "/proc/$1/stat" 2>/dev/null | cut -c 1)
		[ -n "$_s" ] && [ "$_s" != Z ] && [ "$_s" != X ]
	else
		kill -0 "$1" 2>/dev/null
	fi
}

# spawn COMMAND...: runs COMMAND in the background and waits for it, its
# pid in $child meanwhile, so a signal is handled at once (a trap waits for
# a foreground command) and on_signal ends exactly that child.
child=
spawn() {
	"$@" &
	child=$!
	wait "$child"
	_st=$?
	child=
	return "$_st"
}

# on_signal [PID...]: the INT and TERM trap: ends the running child (and
# the given pids), waits for them, exits 130; the EXIT trap then tidies up.
on_signal() {
	trap '' INT TERM
	for _p in $child "$@"; do kill -TERM "$_p" 2>/dev/null; done
	wait
	exit 130
}

# own_character CFG DIR: copies the character a resolved config names (and
# the data table of a regression problem, or the motion capture clip of a
# (mocap ...), (clip FILE.bvh)) into DIR, as character.sx, and
# prints CFG naming it relatively ("character character.sx"), so whatever
# holds DIR is self-contained: edit or remove the original, move the data
# root, and a resume or a replay computes the same.  One gawk does it all
# (share/awk/own.awk); own_more is set to 1 when CFG names node files,
# plug-ins or seed records, for own_nodes, else 0.
own_character() {
	own_more=0
	LC_ALL=C gawk -v share="$share" -v dir="$2" -v tool="$tool" -f "$share/awk/own.awk" "$1"
	case $? in
	0) ;;
	3) own_more=1 ;;
	*) exit 1 ;;
	esac
}

# The tools a batch keeps, and runs and replays with.
batch_tools="gp-init gp-sim gp-select gp-breed gp-evolve gp-address ghost-render"

# binary_store: where the data root keeps one copy of each distinct tool
# binary, stripped of debug information and named by its SHA-256; batches
# hold hard links to it, so a batch costs what its results cost.
# store_binaries and check_binaries ask gp-address once (_store_root), not
# at every use.
binary_store() { printf '%s/.binaries\n' "${_store_root:-$(data_root)}"; }

# sha FILE: its SHA-256, or nothing.
sha() { [ -f "$1" ] && sha256sum <"$1" 2>/dev/null | cut -c 1-64; }

# is_elf FILE: true for an ELF binary (strip it), false for a script.
is_elf() { [ "$(od -An -tx1 -N4 "$1" 2>/dev/null | tr -d ' ')" = 7f454c46 ]; }

# store_tool SRC: stores SRC (stripped when a binary), checked against SRC:
# a script byte for byte, a binary by its sections (whole, and of the
# sizes of SRC's code and data: a cut-short ELF file has lost its section
# table).  Prints the SHA-256 it is stored under; on failure says why.
store_tool() {
	_tmp=$(binary_store)/.tmp.${1##*/}
	rm -f "$_tmp"
	if is_elf "$1"; then
		_why=$(strip --strip-debug -o "$_tmp" "$1" 2>&1) &&
			_v1=$(size "$1" 2>&1 | awk 'NR == 2 { print $1, $2, $3 }') &&
			_v2=$(size "$_tmp" 2>&1 | awk 'NR == 2 { print $1, $2, $3 }') &&
			[ -n "$_v1" ] && [ "$_v1" = "$_v2" ] ||
			_why=${_why:-the code and data of the stripped copy differ from $1}
	else
		_why=$(cp "$1" "$_tmp" 2>&1) && cmp -s "$1" "$_tmp" || _why=${_why:-the copy differs from $1}
	fi
	if [ -n "$_why" ] || [ ! -s "$_tmp" ]; then
		rm -f "$_tmp"
		say "cannot store ${1##*/}: ${_why:-empty copy}"
		return 1
	fi
	_sum=$(sha "$_tmp")
	if [ -n "$_sum" ] && [ "$(sha "$(binary_store)/$_sum")" = "$_sum" ]; then
		rm -f "$_tmp"
	elif [ -z "$_sum" ] || ! mv -f "$_tmp" "$(binary_store)/$_sum"; then
		rm -f "$_tmp"
		say "cannot store ${1##*/} in $(binary_store)"
		return 1
	fi
	printf '%s\n' "$_sum"
}

# link_tool SUM TOOL DIR: DIR/TOOL becomes the stored binary SUM (a hard
# link, or a copy where links cannot be made), checked by its SHA-256.
link_tool() {
	[ "$3/$2" -ef "$(binary_store)/$1" ] && return 0
	_new=$3/.$2.new
	rm -f "$_new"
	{ ln "$(binary_store)/$1" "$_new" 2>/dev/null || cp "$(binary_store)/$1" "$_new" 2>/dev/null; } &&
		[ "$(sha "$_new")" = "$1" ] && mv -f "$_new" "$3/$2" && return 0
	rm -f "$_new"
	say "cannot write $3/$2"
	return 1
}

# store_binaries BINDIR DIR: stores the batch tools of BINDIR and links
# them into DIR, printing "SUM TOOL" lines; exits 1 naming the tools still
# missing when one of them cannot be stored (a full disk, say).
store_binaries() {
	_store_root=$(data_root)
	mkdir -p "$(binary_store)" || die "cannot create $(binary_store)"
	take_lock 7 "$(binary_store)/lock" "the binary store $(binary_store)" 60
	rm -f "$(binary_store)"/.tmp.* || die "cannot tidy $(binary_store)"
	_left=
	for _t in $batch_tools; do [ -x "$1/$_t" ] && _left="$_left $_t"; done
	for _t in gp-init gp-sim gp-select gp-breed gp-evolve; do
		[ -x "$1/$_t" ] || die "the batch is not set up: no $1/$_t to run it with"
	done
	for _t in $_left; do
		{ _sum=$(store_tool "$1/$_t") && link_tool "$_sum" "$_t" "$2"; } ||
			die "the batch is not set up: $2 lacks$_left"
		printf '%s %s\n' "$_sum" "$_t"
		_left=${_left# "$_t"}
	done
	exec 7>&-
}

# check_binaries LIST DIR BINDIR: before a resume, every tool LIST names
# ("SUM TOOL" lines) is in DIR with its SHA-256, put back from the store or
# from BINDIR when that is the same build; exits 1 naming what is missing.
check_binaries() {
	_bad=
	while read -r _sum _t; do
		[ "$(sha "$2/$_t")" = "$_sum" ] || _bad="$_bad $_sum:$_t"
	done <"$1"
	[ -n "$_bad" ] || return 0
	_store_root=$(data_root)
	mkdir -p "$(binary_store)" || die "cannot create $(binary_store)"
	take_lock 7 "$(binary_store)/lock" "the binary store $(binary_store)" 60
	for _b in $_bad; do
		_sum=${_b%%:*} _t=${_b#*:}
		if [ "$(sha "$(binary_store)/$_sum")" != "$_sum" ] && [ -x "$3/$_t" ]; then
			_got=$(store_tool "$3/$_t") || die "$2 lacks $_t"
			[ "$_got" = "$_sum" ] || die "$2/$_t is missing or damaged and $3/$_t is another build"
		fi
		[ "$(sha "$(binary_store)/$_sum")" = "$_sum" ] || die "$2/$_t is missing or damaged, with no copy to restore it from"
		link_tool "$_sum" "$_t" "$2" || die "$2 lacks $_t"
		progress "restored $2/$_t"
	done
	exec 7>&-
}
