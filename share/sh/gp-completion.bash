# gp toolkit: bash completion.  Source it from ~/.bashrc:
#   . /usr/local/share/gp/sh/gp-completion.bash
# pls, pcp, prm, pcd, gp-tui and gp-plot complete pipeline addresses; the
# genetic tools (gp-evolve, gp-batch, gp-init, gp-sim, gp-select, gp-breed,
# gp-blend, ghost-render) complete their options, shipped config names
# after -c, config keys after --, and run or batch addresses.  Addresses are
# completed one level at a time from the data root ($GP_DATA_ROOT) by
# "pls --complete"; config keys come from "gp-init --print-config".

_gp_share=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." 2>/dev/null && pwd)

# Sets COMPREPLY to the addresses that continue WORD.
_gp_addresses() {
	local word=$1 prefix=
	if [[ $COMP_WORDBREAKS == *:* && $word == *:* ]]; then
		prefix=${word%:*}:
	fi
	local IFS=$'\n' candidate
	COMPREPLY=()
	for candidate in $(command pls --complete "$word" 2>/dev/null); do
		case $candidate in
		*: | *.) ;;
		*) candidate="$candidate " ;;   # a full address: end the word
		esac
		COMPREPLY+=("${candidate#"$prefix"}")
	done
	compopt -o nospace 2>/dev/null
}

# The shipped configs' names, and the files that continue WORD.
_gp_configs() {
	local word=$1 names= f
	for f in "$_gp_share"/configs/*.cfg; do
		[ -f "$f" ] || continue
		f=${f##*/}
		names="$names ${f%.cfg}"
	done
	COMPREPLY=($(compgen -W "$names" -- "$word") $(compgen -f -- "$word"))
}

# --KEY= for every config key.
_gp_keys() {
	local word=$1 keys
	keys=$(command gp-init -c /dev/null --print-config 2>/dev/null | awk '{ printf "--%s= ", $1 }')
	keys="$keys --stopFitness= --sshloginfile="
	COMPREPLY=($(compgen -W "$keys" -- "$word"))
	compopt -o nospace 2>/dev/null
}

_gp_complete() {
	local line word prev options addresses=1
	# Take the whole word from the line: bash splits words at ":".
	line=${COMP_LINE:0:COMP_POINT}
	word=${line##*[[:space:]]}
	prev=${line%"$word"}
	prev=${prev%"${prev##*[![:space:]]}"}
	prev=${prev##*[[:space:]]}
	local common='-c -s -g -j -v --print-config -h --help --version'
	case $1 in
	pls) options='-p -f -s -e -h --help --version' ;;
	pcp) options='-n -v -i -f -h --help --version' ;;
	prm) options='-n -i -v -h --help --version' ;;
	gp-tui) options='--refresh -h --help --version' ;;
	gp-plot) options='-t -s --runs --table -o --size -v -h --help --version' ;;
	gp-evolve) options='-c -s -j -v --until --samples --force -h --help --version' ;;
	gp-batch) options='-c -n -j -s -d -v --slurm --finish -h --help --version' ;;
	ghost-render) options="$common -o --trace --generation --force --ghosts --every --spacing --size --no-ground --no-shadows --camera --look --fov --test --obj --frames --grid" ;;
	gp-init) options="$common --samples" ;;
	gp-sim) options="$common --trace" ;;
	gp-select) options="$common --best --crowd --stats" ;;
	gp-breed) options="$common --crowd" ;;
	gp-blend) options="$common --stable-name --unstable-name"; addresses=0 ;;
	*) options='' ;;
	esac
	case $1 in
	gp-init | gp-sim | gp-select | gp-breed) addresses=0 ;;
	esac
	if [[ $prev == -c ]]; then
		case $1 in pls | pcp | prm | pcd | gp-tui | gp-plot) ;; *) _gp_configs "$word"; return ;; esac
	fi
	if [[ $word == --* ]]; then
		case $1 in
		gp-evolve | gp-batch | gp-init | gp-sim | gp-select | gp-breed | gp-blend | ghost-render)
			_gp_keys "$word"
			COMPREPLY+=($(compgen -W "$options" -- "$word"))
			return ;;
		esac
	fi
	if [[ $word == -* ]]; then
		COMPREPLY=($(compgen -W "$options" -- "$word"))
		return
	fi
	if [[ $addresses == 1 && ( $word == *:* || $1 == p* || $1 == gp-tui || -z $word || $word != */* ) ]]; then
		_gp_addresses "$word"
		[[ ${#COMPREPLY[@]} -gt 0 || $word == *:* ]] && return
	fi
	COMPREPLY=($(compgen -f -- "$word"))
}

complete -F _gp_complete pls pcp prm pcd gp-tui gp-plot gp-evolve gp-batch ghost-render \
	gp-init gp-sim gp-select gp-breed gp-blend
