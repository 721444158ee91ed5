#!/bin/sh
# Every tool has a man page, and every option its --help lists is
# described there (named by an Fl macro: .It Fl -movie, .Op Fl -gait).
. tests/sh/tap.sh

# lacks PAGE HELP: the options HELP spells (--long and -x) that PAGE
# does not name, one a line.
lacks() {
	{ grep -o -- '--[a-z][a-z0-9-]*' "$2"; grep -o -- '\(^\|[[ ,|]\)-[a-zA-Z]\b' "$2" | sed 's/^[[ ,|]//'; } |
		sort -u | while read -r o; do
			name=${o#-}
			grep -Eq -- "Fl ([^ ]+ )*$name([^a-zA-Z0-9-]|\$)|Fl [a-zA-Z]*${name#-}( |\$)" "$1" || echo "$o"
		done
}

tools="ghost-render gp-address gp-batch gp-blend gp-breed gp-evolve gp-init gp-plot gp-select gp-sim gp-tui gp-view pcp pls prm"
for t in $tools; do
	page=share/man/man1/$t.1
	if [ ! -f "$page" ]; then
		not_ok "$t has a man page"
	elif ! "$B/$t" --help >"$T/help" 2>&1 || ! grep -q -- '--version' "$T/help"; then
		not_ok "$t --help exits 0 and lists --version"
	else
		missing=$(lacks "$page" "$T/help" | tr '\n' ' ')
		if [ -z "$missing" ]; then ok "$t(1) names every option of $t --help"; else not_ok "$t(1) lacks: $missing"; fi
	fi
done

# The check finds what a page leaves out: ghost-render(1) without its
# --movie entries, and pls(1) without -e.
"$B/ghost-render" --help >"$T/help"
grep -v 'Fl -movie' share/man/man1/ghost-render.1 >"$T/page"
[ "$(lacks "$T/page" "$T/help")" = "--movie" ] && ok "a page without --movie is found lacking it" ||
	not_ok "a page without --movie: $(lacks "$T/page" "$T/help")"
"$B/pls" --help >"$T/help"
grep -v 'Fl e\b' share/man/man1/pls.1 >"$T/page"
[ "$(lacks "$T/page" "$T/help")" = "-e" ] && ok "a page without -e is found lacking it" ||
	not_ok "a page without -e: $(lacks "$T/page" "$T/help")"
done_testing
