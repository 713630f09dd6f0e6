# Sourced by the run scripts: prepare_run_dir DIR [SUBFOLDER...] empties DIR
# for a new run only when it is new, empty, or an earlier run's folder of this
# kind (every entry one the run itself writes); anything else is refused with
# the entry named, so a mistyped folder argument loses nothing.
# Without subfolders, "an earlier run's" is decided by cablesim itself (the
# caller passes "${RUN_FORCE[@]}" on to it), as for any cablesim --out.
RUN_FORCE=()
prepare_run_dir() {
    local dir=$1
    shift
    RUN_FORCE=()
    if [ ! -e "$dir" ]; then
        mkdir -p "$dir"
        return 0
    fi
    if [ ! -d "$dir" ]; then
        echo "$(basename "$0"): $dir exists and is not a folder: give another output folder" >&2
        return 1
    fi
    [ -n "$(ls -A "$dir")" ] || return 0
    if [ $# = 0 ]; then
        RUN_FORCE=(--force)
        return 0
    fi
    local e ok s
    for e in "$dir"/* "$dir"/.[!.]*; do
        [ -e "$e" ] || [ -L "$e" ] || continue
        ok=0
        for s in "$@"; do
            [ "$(basename "$e")" = "$s" ] && ok=1
        done
        if [ $ok = 0 ] || [ -L "$e" ]; then
            echo "$(basename "$0"): $dir holds '$(basename "$e")', which an earlier run did not write:" \
                "not replacing it; give a fresh or an earlier run's folder" >&2
            return 1
        fi
    done
    # each subfolder a run's own (cablesim's --force rule), before removing anything
    for s in "$@"; do
        e=$dir/$s
        if [ -d "$e" ] && [ -n "$(ls -A "$e")" ] && ! [ -e "$e/timeseries.csv" ] && ! [ -e "$e/summary.txt" ]; then
            echo "$(basename "$0"): $e holds no run's files: not replacing it" >&2
            return 1
        fi
    done
    rm -rf -- "$dir"
    mkdir -p "$dir"
}
