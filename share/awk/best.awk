# best.awk: functions gp-evolve's bookkeeping shares (gawk -f best.awk -e
# PROGRAM): a record's fitness field, and the rule by which a generation's
# best replaces best.sx (gp-evolve(1)).

# fit(REC): the text of REC's (fitness X), "" when it has none.
function fit(r) {
	if (!sub(/.*\(fitness /, "", r)) return ""
	sub(/\).*/, "", r)
	return r
}

# beats(F, WAS, HAVE): whether fitness F replaces best.sx, whose record
# scored again in this generation has fitness WAS (HAVE 0: no best.sx
# yet): F is a number, not NaN, and fitter (the earlier of equals stays;
# a best.sx scoring NaN gives way).
function beats(f, was, have) {
	if (f == "" || tolower(f) ~ /nan/) return 0
	return !have || tolower(was) ~ /nan/ || f + 0 > was + 0
}
