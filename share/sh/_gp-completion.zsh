#compdef pls pcp prm pcd gp-tui gp-plot gp-evolve gp-batch ghost-render gp-init gp-sim gp-select gp-breed gp-blend
# gp toolkit: zsh completion.  Put this directory in $fpath before compinit,
# or source the file after it.
# pls, pcp, prm, pcd, gp-tui and gp-plot complete pipeline addresses; the
# genetic tools complete their options, shipped config names after -c,
# config keys after --, and run or batch addresses.  Addresses are completed
# one level at a time from the data root ($GP_DATA_ROOT) by "pls --complete";
# config keys come from "gp-init --print-config".

typeset -g _gp_share=${${(%):-%x}:A:h:h}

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

# A shipped config by name, or a file.
_gp_config() {
	local -a names
	names=(${_gp_share}/configs/*.cfg(N:t:r))
	(( $#names )) && compadd -- "${names[@]}"
	_files
}

# --KEY= for every config key.
_gp_key() {
	local -a keys
	keys=(${(f)"$(command gp-init -c /dev/null --print-config 2>/dev/null | awk '{ print "--" $1 "=" }')"} --stopFitness= --sshloginfile=)
	compadd -S '' -- "${keys[@]}"
}

# An address (a run or batch in the data root) or a path.
_gp_address_or_file() {
	if [[ $PREFIX$SUFFIX == */* ]]; then
		_files
	else
		_gp_address
		_files
	fi
}

_gp_completion() {
	local -a common genetic
	common=('(- *)'{-h,--help}'[show help]' '(- *)--version[show the version]')
	genetic=($common '-c[config]:config:_gp_config' '-s[seed]:seed:' '-g[generation]:generation:'
		'-j[threads]:threads:' '-v[progress on stderr]' '--print-config[print the resolved config]'
		'*:: :->rest')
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
	gp-tui)
		_arguments $common '--refresh[seconds between re-reads]:seconds:' '1:address:_gp_address' ;;
	gp-plot)
		_arguments $common '*-t[term]:term:' '-s[statistic]:stat:(max min mean median)' \
			'--runs[each run too]' '--table[print the numbers]' '-o[output]:file:_files' \
			'--size[WxH]:size:' '-v[report]' '*:run or batch:_gp_address_or_file' ;;
	gp-evolve | gp-batch | ghost-render | gp-init | gp-sim | gp-select | gp-breed | gp-blend)
		if [[ $PREFIX == --* ]]; then
			_gp_key
			_arguments $common '--force' '--until:generation:' '--samples:file:_files' \
				'--generation:generation:' '--trace:file:_files' '--best:count:' '--stats:file:_files' \
				'--crowd' '--slurm' '--finish' '--refresh'
			return
		fi
		if [[ $words[CURRENT-1] == -c ]]; then
			_gp_config
			return
		fi
		case $service in
		gp-evolve | gp-batch | ghost-render)
			_arguments $common '-c[config]:config:_gp_config' '-s[seed]:seed:' '-j[jobs]:count:' \
				'-n[runs]:count:' '-d[description]:text:' '-g[generation]:generation:' '-o[output]:file:_files' \
				'-v[progress on stderr]' '*:address:_gp_address_or_file' ;;
		*)
			_arguments $common '-c[config]:config:_gp_config' '-s[seed]:seed:' '-g[generation]:generation:' \
				'-j[threads]:threads:' '-v[progress on stderr]' '*:file:_files' ;;
		esac ;;
	esac
}

if [[ $zsh_eval_context[-1] == loadautofunc ]]; then
	_gp_completion "$@"
else
	compdef _gp_completion pls pcp prm pcd gp-tui gp-plot gp-evolve gp-batch ghost-render \
		gp-init gp-sim gp-select gp-breed gp-blend
fi
