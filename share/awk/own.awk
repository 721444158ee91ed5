#!/usr/bin/gawk -f
# A run's or batch's own copy of the character a resolved config names, in
# one process (sourced by own_character in share/sh/gp-common.sh):
#
#   gawk -v share=SHARE -v dir=DIR -v tool=TOOL -f own.awk CFG >NAMED.cfg
#
# Copies the character (the config's last "character NAME-OR-PATH" line;
# a name is SHARE/characters/NAME.sx) into DIR as character.sx, and with it
# the data table of a regression problem, "(table FILE)", and the motion
# capture clip of a "(clip FILE.bvh)" outside comments, each relative to
# the character's directory unless absolute and kept in DIR under its own
# base name, the character naming it so.  Prints CFG with every
# "character" line as "character character.sx".  Files are copied byte for
# byte (LC_ALL=C, whole files read as one record).  Exits 0, or 3 when CFG
# has "nodes", "plugins" or "initSeed" lines (own_nodes copies those); on failure prints
# "TOOL: MESSAGE" on stderr and exits 1, having printed nothing.

function fail(msg,    out, i, c) {
	# As say does: control characters shown as \xNN.
	out = ""
	for (i = 1; i <= length(msg); i++) {
		c = substr(msg, i, 1)
		out = out (c in hex ? hex[c] : c)
	}
	printf "%s: %s\n", tool, out > "/dev/stderr"
	failed = 1
	exit 1
}

# The whole of a file, or fail with MSG when it cannot be read.
function slurp(path, msg,    saved, text, st) {
	saved = RS
	RS = "^$"
	text = ""
	st = (getline text < path)
	RS = saved
	if (st < 0) fail(msg)
	close(path)
	return text
}

function put(path, text, msg) {
	printf "%s", text > path
	if (close(path) != 0) fail(msg)
}

function dir_of(path) {
	if (path !~ /\//) return "."
	sub(/\/+[^\/]*$/, "", path)
	return path == "" ? "/" : path
}

function base_of(path) {
	sub(/.*\//, "", path)
	return path
}

# The last position p in line (before any ';' when nosemi) where the text
# from p matches re, or 0.
function last_at(line, head, re, nosemi,    p, q, limit, best) {
	limit = length(line)
	if (nosemi && (q = index(line, ";")) > 0) limit = q - 1
	best = 0
	p = 0
	while ((q = index(substr(line, p + 1), head)) > 0) {
		p += q
		if (p > limit) break
		if (substr(line, p) ~ re) best = p
	}
	return best
}

# line with its first match of re replaced by text.
function replace_first(line, re, text) {
	if (!match(line, re)) return line
	return substr(line, 1, RSTART - 1) text substr(line, RSTART + RLENGTH)
}

BEGIN {
	for (i = 1; i < 32; i++) hex[sprintf("%c", i)] = sprintf("\\x%02x", i)
	hex[sprintf("%c", 127)] = "\\x7f"
}

{ cfg[++n] = $0 }
/^character[[:space:]]/ { c = $0; sub(/^character[[:space:]]+/, "", c) }

END {
	if (failed) exit 1
	f = (c ~ /\// || c ~ /\.sx$/) ? c : share "/characters/" c ".sx"
	text = slurp(f, "no character file for '" c "'")
	nl = split(text, lines, "\n")
	# A file ending in a newline splits into a last empty piece.
	if (nl > 0 && lines[nl] == "" && text ~ /\n$/) nl--
	# The table: on the first line that has one, its last (table X).
	for (i = 1; i <= nl && t == ""; i++)
		if ((p = last_at(lines[i], "(table ", "^\\(table [^)]*\\)", 0)) > 0) {
			t = substr(lines[i], p + 7)
			t = substr(t, 1, index(t, ")") - 1)
		}
	# The clip: the first line with one before any ';', its last.
	for (i = 1; i <= nl && m == ""; i++)
		if ((p = last_at(lines[i], "(clip ", "^\\(clip [^)]*\\.bvh\\)", 1)) > 0) {
			m = substr(lines[i], p + 6)
			m = substr(m, 1, index(m, ")") - 1)
		}
	if (t != "") {
		tf = t ~ /^\// ? t : dir_of(f) "/" t
		put(dir "/" base_of(t), slurp(tf, "cannot copy " tf " into " dir), "cannot copy " tf " into " dir)
	}
	if (m != "") {
		mf = m ~ /^\// ? m : dir_of(f) "/" m
		put(dir "/" base_of(m), slurp(mf, "cannot copy " mf " into " dir), "cannot copy " mf " into " dir)
	}
	if (t != "" || m != "") {
		out = ""
		for (i = 1; i <= nl; i++) {
			line = lines[i]
			if (t != "") line = replace_first(line, "\\(table [^)]*\\)", "(table " base_of(t) ")")
			if (m != "" && line !~ /^[[:space:]]*;/) line = replace_first(line, "\\(clip [^)]*\\.bvh\\)", "(clip " base_of(m) ")")
			out = out line (i < nl || text ~ /\n$/ ? "\n" : "")
		}
		text = out
	}
	put(dir "/character.sx", text, "cannot write " dir "/character.sx")
	for (i = 1; i <= n; i++) {
		split(cfg[i], w, " ")
		print (w[1] == "character" ? "character character.sx" : cfg[i])
		if (w[1] == "nodes" || w[1] == "plugins" || w[1] == "initSeed") more = 1
	}
	exit (more ? 3 : 0)
}
