# gp toolkit: shell functions for the data root.  Source this file from a
# POSIX shell (sh, dash, bash, zsh, ksh):   . /usr/local/share/gp/sh/gp-functions.sh
#
# CHAR below is the start of a character name ("bip" matches biped and
# bipedbalance); leave it out to match every character.  Every function
# passes its result through pls, so the exit status is 1 when nothing matches.

# pcd ADDRESS: change to the one directory an address names.
pcd() {
	if [ $# -ne 1 ]; then
		echo "usage: pcd ADDRESS" >&2
		return 2
	fi
	_gp_dir=$(pls -p -- "$1") || return 1
	case $_gp_dir in
	*'
'*)
		echo "pcd: $1 matches more than one directory" >&2
		return 1 ;;
	esac
	cd -- "$_gp_dir" || return 1
}

# plsbatch CHAR N: every directory of batch N (batch-00N) of CHAR.
plsbatch() {
	if [ $# -ne 2 ]; then
		echo "usage: plsbatch CHAR N" >&2
		return 2
	fi
	case $2 in
	*[!0-9]* | '') _gp_batch=$2 ;;
	*) _gp_batch=$(printf '%03d' "$2") ;;
	esac
	pls "+:+:+:$1+.batch-$_gp_batch:+:+:+"
}

# plsvis [CHAR]: the visualisation outputs (Section level).
plsvis() {
	pls "+:+:visualisation:${1-}+.+:+:+"
}

# plstiff, plspng, plsobj, plsmpeg [CHAR]: visualisation output of one
# format, empty directories marked.
plstiff() {
	pls -e "+:+:visualisation:${1-}+.+:+:+:tif+"
}

plspng() {
	pls -e "+:+:visualisation:${1-}+.+:+:+:png"
}

plsobj() {
	pls -e "+:+:visualisation:${1-}+.+:+:+:obj"
}

plsmpeg() {
	pls -e "+:+:visualisation:${1-}+.+:+:+:mp+"
}

# plsconfig [CHAR]: the configuration of every batch (the data runs).
plsconfig() {
	pls "+:+:+:${1-}+.+:data:config:+"
}
