#compdef pls pcp prm pcd
# gp toolkit: zsh completion of pipeline addresses for pls, pcp, prm, pcd.
# Put this directory in $fpath before compinit, or source the file after it.
# Addresses are completed one level at a time from the data root
# ($GP_DATA_ROOT) by "pls --complete".

_gp_address() {
	local -a partial final
	local candidate
	for candidate in ${(f)"$(command pls --complete "$PREFIX$SUFFIX" 2>/dev/null)"}; do
		case $candidate in
		*: | *.) partial+=("$candidate") ;;
		*) final+=("$candidate") ;;
		esac
	done
	# The candidates are whole addresses: replace the whole word (-U).
	(( $#partial )) && compadd -U -Q -S '' -- "${partial[@]}"
	(( $#final )) && compadd -U -Q -- "${final[@]}"
	return 0
}

_gp_completion() {
	local -a common
	common=('(- *)'{-h,--help}'[show help]' '(- *)--version[show the version]')
	case $service in
	pls)
		_arguments -s $common \
			'-p[print full paths]' '-f[also list files]' \
			'-s[print sizes]' '-e[mark empty directories]' \
			'*:address:_gp_address' ;;
	pcp)
		_arguments -s $common \
			'-n[dry run]' '-v[verbose]' '-i[ask before overwriting]' \
			'-f[overwrite]' '1:source address:_gp_address' \
			'2:destination address:_gp_address' ;;
	prm)
		_arguments -s $common \
			'-n[dry run]' '-i[ask before removing]' '-v[verbose]' \
			'*:address:_gp_address' ;;
	pcd)
		_arguments '1:address:_gp_address' ;;
	esac
}

if [[ $zsh_eval_context[-1] == loadautofunc ]]; then
	_gp_completion "$@"
else
	compdef _gp_completion pls pcp prm pcd
fi
