# SPDX-License-Identifier: MIT
# bash completion for suspd, suspd-dbc and suspctl. The commands and options are read from the
# programs' own --help (the "commands:" list and the option lines), so a new command or option
# is completed without an edit here. Installed once under each program's name
# (DATADIR/bash-completion/completions/), where bash-completion loads it on first use.

# _suspd_tools_opts PROG [COMMAND]: every option the help of PROG (COMMAND) names.
_suspd_tools_opts()
{
	"$@" --help 2>/dev/null | grep -oE '(^|[][ ,(|])--?[A-Za-z0-9][a-z0-9-]*' |
		sed -E 's/^[][ ,(|]//' | sort -u
}

# _suspd_tools_cmds PROG: the commands of PROG's --help.
_suspd_tools_cmds()
{
	"$1" --help 2>/dev/null | awk '/^commands:/ { on = 1; next } on && /^$/ { exit }
		on && /^  [a-z][a-z-]*( |$)/ { print $1 }'
}

_suspd_tools()
{
	local prog=${COMP_WORDS[0]} cur=${COMP_WORDS[COMP_CWORD]} prev="" cmd="" i
	local -a cmdv=()

	[ "$COMP_CWORD" -gt 0 ] && prev=${COMP_WORDS[COMP_CWORD - 1]}
	if [ "$(basename "$prog")" != suspd ]; then
		for ((i = 1; i < COMP_CWORD; i++)); do
			case ${COMP_WORDS[i]} in
			-*) ;;
			*)
				cmd=${COMP_WORDS[i]}
				break
				;;
			esac
		done
	fi
	[ -n "$cmd" ] && cmdv=("$cmd")
	COMPREPLY=()
	case $prev in
	-i | --interface | --iface)
		COMPREPLY=($(compgen -W "$(ls /sys/class/net 2>/dev/null)" -- "$cur"))
		return
		;;
	--format)
		COMPREPLY=($(compgen -W "json text" -- "$cur"))
		return
		;;
	--style)
		COMPREPLY=($(compgen -W "street race heavy" -- "$cur"))
		return
		;;
	--axle)
		COMPREPLY=($(compgen -W "front rear" -- "$cur"))
		return
		;;
	-c | --config | --state | --save-state)
		COMPREPLY=($(compgen -f -- "$cur"))
		return
		;;
	esac
	if [[ $cur == -* ]]; then
		COMPREPLY=($(compgen -W "$(_suspd_tools_opts "$prog" "${cmdv[@]}")" -- "$cur"))
	elif [ "$(basename "$prog")" != suspd ] && [ -z "$cmd" ]; then
		COMPREPLY=($(compgen -W "$(_suspd_tools_cmds "$prog")" -- "$cur"))
	else
		COMPREPLY=($(compgen -f -- "$cur"))
	fi
}
complete -F _suspd_tools suspd suspd-dbc suspctl
