# gp toolkit: bash completion of pipeline addresses for pls, pcp, prm, pcd.
# Source it from ~/.bashrc:   . /usr/local/share/gp/sh/gp-completion.bash
# Addresses are completed one level at a time from the data root
# ($GP_DATA_ROOT) by "pls --complete".

_gp_complete() {
	local line word prefix options
	# Take the whole word from the line: bash splits words at ":".
	line=${COMP_LINE:0:COMP_POINT}
	word=${line##*[[:space:]]}
	case $1 in
	pls) options='-p -f -s -e -h --help --version' ;;
	pcp) options='-n -v -i -f -h --help --version' ;;
	prm) options='-n -i -v -h --help --version' ;;
	*) options='' ;;
	esac
	if [[ $word == -* ]]; then
		COMPREPLY=($(compgen -W "$options" -- "$word"))
		return
	fi
	prefix=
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

complete -F _gp_complete pls pcp prm pcd
