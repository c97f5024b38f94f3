# bash completion for fivebar-plan and fivebar-sim. Installed as
# share/bash-completion/completions/fivebar-plan and .../fivebar-sim (the same file), so that
# bash-completion loads it on the first <Tab> after either name. Every option of --help, files
# where one is read or written, and the values of every enumerated option (tests/test_completion.sh
# checks them against --help).

_fivebar_files() {  # _fivebar_files CUR [EXT-REGEX]: files (and directories) matching the extensions
  local IFS=$'\n' restore
  restore=$(shopt -p extglob); shopt -s extglob
  if [ -n "${2:-}" ]; then
    COMPREPLY=($(compgen -f -X "!*.@($2)" -- "$1") $(compgen -d -- "$1"))
  else
    COMPREPLY=($(compgen -f -- "$1"))
  fi
  eval "$restore"
  compopt -o filenames 2>/dev/null
}

_fivebar_plan() {
  local cur=${COMP_WORDS[COMP_CWORD]} prev=${COMP_WORDS[COMP_CWORD-1]}
  [ "$COMP_CWORD" -gt 0 ] || prev=""
  local opts="-h --help --version --start --singular --end --t-cross --via --duration --robot
    --working-mode --criterion --vanish --degree --rest-acceleration --paper-ends --rate --snap
    --locus-tolerance -o --output --format --columns --sidecar --no-sidecar --simulate -q --quiet
    --joint-velocity-limit --joint-acceleration-limit --task-speed-limit --workspace --curves
    --resolution --refine --generate --seed --batch --out-dir --jobs --trials --shard --resume
    --merge --optimize --solver --free-ts --torque-limit --max-iter --ipopt-option --errors
    --plant-profile --budget --certify-trials --max-evaluations --ts-bounds --duration-bounds
    --cond-threshold-bounds"
  case $prev in
    --robot) _fivebar_files "$cur" 'yaml|yml'; return ;;
    -o|--output) _fivebar_files "$cur" 'csv|CSV|yaml|YAML|yml'; return ;;
    --sidecar) _fivebar_files "$cur" 'yaml|yml'; return ;;
    --curves) _fivebar_files "$cur" 'csv'; return ;;
    --batch) _fivebar_files "$cur" 'yaml|yml|csv'; return ;;
    --out-dir|--merge) COMPREPLY=($(compgen -d -- "$cur")); compopt -o filenames 2>/dev/null; return ;;
    --working-mode) COMPREPLY=($(compgen -W "elbows-out elbows-in +- -+ ++ --" -- "$cur")); return ;;
    --criterion) COMPREPLY=($(compgen -W "wp-zero reciprocal" -- "$cur")); return ;;
    --format) COMPREPLY=($(compgen -W "csv yaml" -- "$cur")); return ;;
    --columns) COMPREPLY=($(compgen -W "all joints task" -- "$cur")); return ;;
    --optimize) COMPREPLY=($(compgen -W "torque peak time robustness" -- "$cur")); return ;;
    --solver) COMPREPLY=($(compgen -W "ipopt nlopt" -- "$cur")); return ;;
    --errors) COMPREPLY=($(compgen -W "sampled box:" -- "$cur")); compopt -o nospace 2>/dev/null; return ;;
    --plant-profile) COMPREPLY=($(compgen -W "ideal realistic" -- "$cur")); return ;;
    --singular) COMPREPLY=($(compgen -W "auto" -- "$cur")); return ;;
    --start|--end|--t-cross|--via|--duration|--vanish|--degree|--rate|--locus-tolerance|\
    --joint-velocity-limit|--joint-acceleration-limit|--task-speed-limit|--resolution|--refine|\
    --generate|--seed|--jobs|--trials|--shard|--torque-limit|--max-iter|--ipopt-option|--budget|\
    --certify-trials|--max-evaluations|--ts-bounds|--duration-bounds|--cond-threshold-bounds)
      COMPREPLY=(); return ;;  # a number or a pair: nothing to complete
  esac
  COMPREPLY=($(compgen -W "$opts" -- "$cur"))
}

_fivebar_sim() {
  local cur=${COMP_WORDS[COMP_CWORD]} prev=${COMP_WORDS[COMP_CWORD-1]}
  [ "$COMP_CWORD" -gt 0 ] || prev=""
  local opts="-h --help --version --robot --joint-velocity-limit --joint-acceleration-limit
    --task-speed-limit --working-mode --controller --cond-threshold --plant --plant-profile --engine
    --plant-friction --seed --trials --trial --jobs --torque-limit --tolerance --hold --substeps
    --plant-friction-smoothing --encoder-resolution --velocity-noise --friction-compensation --ki
    --integral-limit --delay --no-delay --strict --max-torque-jump --tracked-branch
    --require-confirmation --on-alarm --log --report -q --quiet"
  case $prev in
    --robot) _fivebar_files "$cur" 'yaml|yml'; return ;;
    --log) _fivebar_files "$cur" 'csv'; return ;;
    --report) _fivebar_files "$cur" 'yaml|yml'; return ;;
    --working-mode) COMPREPLY=($(compgen -W "elbows-out elbows-in +- -+ ++ --" -- "$cur")); return ;;
    --controller) COMPREPLY=($(compgen -W "multi-model single-model" -- "$cur")); return ;;
    --plant)
      COMPREPLY=($(compgen -W "nominal scaled: box: sampled realistic realistic+sampled realistic+scaled: realistic+box:" -- "$cur"))
      [[ ${COMPREPLY[0]:-} == *: && ${#COMPREPLY[@]} = 1 ]] && compopt -o nospace 2>/dev/null; return ;;
    --plant-profile) COMPREPLY=($(compgen -W "ideal realistic" -- "$cur")); return ;;
    --engine) COMPREPLY=($(compgen -W "native mujoco" -- "$cur")); return ;;
    --plant-friction) COMPREPLY=($(compgen -W "tanh coulomb stribeck" -- "$cur")); return ;;
    --friction-compensation) COMPREPLY=($(compgen -W "measured desired desired+error none" -- "$cur")); return ;;
    --on-alarm) COMPREPLY=($(compgen -W "carry-on hold" -- "$cur")); return ;;
    --joint-velocity-limit|--joint-acceleration-limit|--task-speed-limit|--cond-threshold|--seed|\
    --trials|--trial|--jobs|--torque-limit|--tolerance|--hold|--substeps|--plant-friction-smoothing|\
    --encoder-resolution|--velocity-noise|--ki|--integral-limit|--max-torque-jump)
      COMPREPLY=(); return ;;
  esac
  if [[ $cur == -* ]]; then
    COMPREPLY=($(compgen -W "$opts" -- "$cur"))
  else
    _fivebar_files "$cur" 'csv|CSV|yaml|YAML|yml'  # the trajectory
  fi
}

complete -F _fivebar_plan fivebar-plan
complete -F _fivebar_sim fivebar-sim
