# Bash completion for koopinv: commands, subcommands, options and their values, built-in study
# names and the run ids of the run database.
# SPDX-License-Identifier: GPL-3.0-or-later
#
# Installed as share/bash-completion/completions/koopinv, where bash-completion loads it the
# first time koopinv is completed; without bash-completion, `source` it from ~/.bashrc.
#
# Everything it offers is read from the koopinv being completed, so it cannot drift from it:
#   commands      the indented words of `koopinv --help` (its Commands sections)
#   subcommands   the lower-case third words of the usage lines of `koopinv help CMD`
#   options       the options `koopinv help CMD` names: in the usage lines (for a subcommand,
#                 its own lines alone), in its option table and in its prose, except those of
#                 another koopinv command quoted in the prose
#   option values from the word after the option in that help: PATH, FILE, REF and names
#                 with a dot complete files, DIR directories, a|b|c the words a, b and c,
#                 NAME the built-in studies; any other (N, A-B, LABEL) nothing
#   study names   the first column of `koopinv studies`
#   run ids       the first column of `koopinv runs list` for the database of the command
#                 line's --db, else $KOOPINV_DB, else ./koopinv.sqlite (never created)

# The commands of `koopinv --help`, one a line.
_koopinv_commands() {
  "$1" --help 2>/dev/null | sed -n 's/^  \([a-z][a-z-]*\)\( .*\)\{0,1\}$/\1/p' | sort -u
}

# The subcommands of command $2, one a line.
_koopinv_subcommands() {
  "$1" help "$2" 2>/dev/null |
    awk -v cmd="$2" '/^$/ { exit } { for (i = 1; i < NF; i++) if ($i == "koopinv" && $(i + 1) == cmd) {
                       if ($(i + 2) ~ /^[a-z][a-z-]*$/) print $(i + 2); break } }' | sort -u
}

# The options of command $2 (subcommand $3, may be empty), one a line: see the header.
_koopinv_options() {
  "$1" help "$2" 2>/dev/null | awk -v cmd="$2" -v sub_="$3" '
    function emit(text,   n, words, i, w) {
      n = split(text, words, /[^-A-Za-z0-9]+/)
      for (i = 1; i <= n; i++) { w = words[i]; if (w ~ /^(-[a-z]|--[a-z][a-z-]*)$/) print w }
    }
    BEGIN { usage = 1; mine = 1 }
    /^$/ { usage = 0; next }
    usage {
      # A usage line starts "Usage: koopinv CMD" or "koopinv CMD"; other lines continue one.
      line = $0; sub(/^Usage: +/, "", line); sub(/^ +/, "", line)
      if (line ~ ("^koopinv " cmd "( |$)")) {
        split(line, w, / +/)
        mine = (sub_ == "" || w[3] == sub_)
      }
      if (mine) emit(line)
      next
    }
    /^ +(-[a-z], )?--[a-z]/ { emit($0); next }
    { line = $0; gsub(/\047koopinv [^\047]*\047/, "", line); emit(line) }
  ' | sort -u
}

# The word that follows option $3 of command $2 in its help ("PATH", "csv|json"), or nothing
# when the option takes no value.
_koopinv_option_value() {
  "$1" help "$2" 2>/dev/null | awk -v opt="$3" '
    {
      n = split($0, w, / /)
      for (i = 1; i < n; i++) {
        word = w[i]; gsub(/^[[(]+/, "", word); gsub(/[]),;]+$/, "", word)
        if (word != opt) continue
        # The first mention decides.
        value = w[i + 1]; gsub(/[]),;]+$/, "", value)
        if (value ~ /^[A-Z][A-Z0-9_\/,-]*$/ || value ~ /^[a-z0-9_]+([.|][a-z0-9_]+)+$/) print value
        exit
      }
    }'
}

# The built-in studies (and the names of several, such as paper, unless $2 is "single").
_koopinv_studies() {
  if [[ $2 == single ]]; then
    "$1" studies 2>/dev/null | awk '$2 != "the" || $3 != "studies" { print $1 }'
  else
    "$1" studies 2>/dev/null | awk '{ print $1 }'
  fi
}

# The run ids of the database $2 (empty: koopinv's default), newest first.
_koopinv_run_ids() {
  local -a db_option=()
  [[ -n $2 ]] && db_option=(--db "$2")
  "$1" runs list "${db_option[@]}" --limit 1000 2>/dev/null | awk '$1 ~ /^[0-9]+$/ { print $1 }'
}

# COMPREPLY from the words $2 (one a line) that start with $1.
_koopinv_reply_words() {
  local word
  while IFS= read -r word; do
    [[ -n $word && $word == "$1"* ]] && COMPREPLY+=("$word")
  done <<<"$2"
}

_koopinv_reply_files() {
  compopt -o filenames 2>/dev/null
  local pattern=$2 line
  if [[ $pattern == dirs ]]; then
    while IFS= read -r line; do COMPREPLY+=("$line"); done < <(compgen -d -- "$1")
  elif [[ -n $pattern ]]; then
    while IFS= read -r line; do COMPREPLY+=("$line"); done < <(compgen -d -- "$1"; compgen -f -X "!$pattern" -- "$1")
  else
    while IFS= read -r line; do COMPREPLY+=("$line"); done < <(compgen -f -- "$1")
  fi
}

_koopinv() {
  COMPREPLY=()
  local koopinv=${COMP_WORDS[0]} cur=${COMP_WORDS[COMP_CWORD]} prev=""
  # A command typed as ~/bin/koopinv reaches us with its tilde unexpanded.
  # shellcheck disable=SC2088
  [[ $koopinv == "~/"* ]] && koopinv=$HOME/${koopinv#"~/"}
  ((COMP_CWORD > 0)) && prev=${COMP_WORDS[COMP_CWORD - 1]}
  # --db=PATH: bash splits the word at "=".
  if [[ $cur == "=" ]]; then
    prev=${COMP_WORDS[COMP_CWORD - 1]} cur=""
  elif [[ $prev == "=" ]] && ((COMP_CWORD > 1)); then
    prev=${COMP_WORDS[COMP_CWORD - 2]}
  fi

  # The command, its subcommand, the database named, and how many positional words precede.
  local command="" sub="" db="" i word
  local -i positional=0
  for ((i = 1; i < COMP_CWORD; i++)); do
    word=${COMP_WORDS[i]}
    case $word in
      --db) db=${COMP_WORDS[i + 1]}; [[ $db == "=" ]] && db=${COMP_WORDS[i + 2]} ;;
      --db=*) db=${word#--db=} ;;
    esac
    [[ $word == -* || $word == "=" || ${COMP_WORDS[i - 1]} == "=" ]] && continue
    # The value of an option that takes one is no positional word.
    if [[ ${COMP_WORDS[i - 1]} == -* && -n $command ]] &&
      [[ -n $(_koopinv_option_value "$koopinv" "$command" "${COMP_WORDS[i - 1]}") ]]; then
      continue
    fi
    if [[ -z $command ]]; then
      command=$word
    elif [[ -z $sub && $positional -eq 0 ]] && _koopinv_subcommands "$koopinv" "$command" | grep -qx -- "$word"; then
      sub=$word
    else
      positional+=1
    fi
  done

  if [[ -z $command ]]; then
    if [[ $cur == -* ]]; then
      _koopinv_reply_words "$cur" $'--help\n--version'
    else
      _koopinv_reply_words "$cur" "$(_koopinv_commands "$koopinv")"$'\nhelp'
    fi
    return 0
  fi
  if [[ $command == help ]]; then
    ((positional == 0)) && _koopinv_reply_words "$cur" "$(_koopinv_commands "$koopinv")"
    return 0
  fi

  # The value of the option before the cursor.
  if [[ $prev == -* ]]; then
    local value
    value=$(_koopinv_option_value "$koopinv" "$command" "$prev")
    if [[ -n $value ]]; then
      case $value in
        *\|*) _koopinv_reply_words "$cur" "${value//|/$'\n'}" ;;
        DIR | *_DIR) _koopinv_reply_files "$cur" dirs ;;
        NAME) _koopinv_reply_words "$cur" "$(_koopinv_studies "$koopinv")" ;;
        PATH | FILE | REF | *.*) _koopinv_reply_files "$cur" "" ;;
      esac
      return 0
    fi
  fi

  if [[ $cur == -* ]]; then
    # Every command takes --help, which not every help lists.
    _koopinv_reply_words "$cur" "$( (_koopinv_options "$koopinv" "$command" "$sub"; [[ -n $sub ]] || echo --help) | sort -u)"
    return 0
  fi

  local subcommands
  subcommands=$(_koopinv_subcommands "$koopinv" "$command")
  if [[ -z $sub && -n $subcommands && $positional -eq 0 ]]; then
    _koopinv_reply_words "$cur" "$subcommands"
    return 0
  fi

  case $command:$sub in
    run:* ) _koopinv_reply_words "$cur" "$(_koopinv_studies "$koopinv")"; _koopinv_reply_files "$cur" "*.json" ;;
    studies:show) ((positional == 0)) && _koopinv_reply_words "$cur" "$(_koopinv_studies "$koopinv" single)" ;;
    design:* | simulate-rig:*)
      if ((positional == 0)); then
        _koopinv_reply_words "$cur" "$(_koopinv_studies "$koopinv" single)"
        _koopinv_reply_files "$cur" "*.json"
      else
        _koopinv_reply_files "$cur" dirs
      fi ;;
    runs:show | runs:export) ((positional == 0)) && _koopinv_reply_words "$cur" "$(_koopinv_run_ids "$koopinv" "$db")" ;;
    runs:diff) ((positional < 2)) && _koopinv_reply_words "$cur" "$(_koopinv_run_ids "$koopinv" "$db")" ;;
    runs:delete | report:*) _koopinv_reply_words "$cur" "$(_koopinv_run_ids "$koopinv" "$db")" ;;
    feedforward:*) ((positional == 0)) && _koopinv_reply_words "$cur" "$(_koopinv_run_ids "$koopinv" "$db")" ;;
    db:merge) _koopinv_reply_files "$cur" "*.sqlite" ;;
    identify:*) _koopinv_reply_files "$cur" dirs ;;
    compare:*) _koopinv_reply_files "$cur" "" ;;
  esac
  return 0
}

complete -F _koopinv koopinv
