#!/usr/bin/env bash
# Runs every shipped config (configs/*.ron) with two `dem` binaries and compares every output file byte for
# byte: what `dem run` or `dem sweep` writes into its folder, and what it prints on stdout. Left out of the
# comparison: wall times (the `wall time:` lines of summary.txt and stdout, the `wall_s` column of
# results.csv, `wall_seconds` of the cases kept in cases/NNN.ron, the charts a sweep draws against `wall_s`)
# and, unless --legacy-snapshots, the snapshots/ folders (their format is the new binary's choice). stderr (progress, with elapsed seconds) is kept
# beside the outputs but not compared.
#
#   scripts/same_outputs.sh [--old BIN | --old-rev REV] [--new BIN] [--work DIR] [--only old|new]
#                           [--legacy-snapshots] [CONFIG…]
#
# --old BIN       the binary before the change (default: built from --old-rev, default `main`, in a temporary
#                 git worktree with `cargo build --release -p dem-cli --locked`)
# --new BIN       the binary after (default: `cargo build --release -p dem-cli --locked` of this tree)
# --work DIR      where the runs go (default target/same-outputs); a config whose run with a binary finished
#                 there (DIR/old/NAME.done) is not run again, so a long comparison can be resumed
# --only old|new  run that binary's side only (e.g. the old one first, while the new is being written);
#                 no comparison
# --legacy-snapshots  run `dem run` of the new binary with `--snapshot-format vtk` and compare the snapshots too
# CONFIG…         the configs to compare (default: every configs/*.ron)
#
# The runs use RAYON_NUM_THREADS (default 1: outputs are bit-identical for any thread count, but a sweep's
# summary names its thread count) under `nice -n 19`. Exit status 0 if every output is the same.
set -euo pipefail
repo="$(cd "$(dirname "$0")/.." && pwd)"
old="" old_rev="main" new="" work="$repo/target/same-outputs" legacy=0 only="" configs=()
while [[ $# -gt 0 ]]; do
    case "$1" in
        --old) old="$2"; shift 2 ;;
        --old-rev) old_rev="$2"; shift 2 ;;
        --new) new="$2"; shift 2 ;;
        --work) work="$2"; shift 2 ;;
        --legacy-snapshots) legacy=1; shift ;;
        --only) only="$2"; shift 2 ;;
        -h|--help) sed -n '2,25p' "$0"; exit 0 ;;
        *) configs+=("$1"); shift ;;
    esac
done
[[ ${#configs[@]} -gt 0 ]] || configs=("$repo"/configs/*.ron)
mkdir -p "$work"
work="$(cd "$work" && pwd)"
export RAYON_NUM_THREADS="${RAYON_NUM_THREADS:-1}"

if [[ -z "$old" && "$only" != new ]]; then
    src="$work/old-src"
    if [[ ! -x "$work/dem-old" ]]; then
        rm -rf "$src"
        git -C "$repo" worktree add --detach "$src" "$old_rev" >/dev/null
        (cd "$src" && nice -n 19 cargo build --release --locked -p dem-cli)
        cp "$src/target/release/dem" "$work/dem-old"
        git -C "$repo" worktree remove --force "$src"
    fi
    old="$work/dem-old"
fi
if [[ -z "$new" && "$only" != old ]]; then
    (cd "$repo" && nice -n 19 cargo build --release --locked -p dem-cli)
    new="$repo/target/release/dem"
fi

# The command of a config: a sweep file is run with `dem sweep`, a scene with `dem run`.
command_of() {
    if grep -v '^[[:space:]]*//' "$1" | grep -m1 -q '^[[:space:]]*Sweep'; then echo sweep; else echo run; fi
}

# Runs config $2 with binary $3 into $work/$1/NAME (the same relative --out for both binaries, so that the
# folder names printed are the same).
run_one() {
    local side="$1" config="$2" bin="$3" name kind extra=()
    name="$(basename "$config" .ron)"
    kind="$(command_of "$config")"
    [[ -f "$work/$side/$name.done" ]] && return 0
    rm -rf "$work/$side/out/$name"
    mkdir -p "$work/$side/out"
    if [[ "$side" == new && "$kind" == run && $legacy == 1 ]]; then extra=(--snapshot-format vtk); fi
    local start=$SECONDS status=0
    (cd "$work/$side" && nice -n 19 "$bin" "$kind" "$config" --out "out/$name" "${extra[@]}" \
        >"out/$name.stdout" 2>"out/$name.stderr") || status=$?
    echo "$status" >"$work/$side/out/$name.status"
    echo "  $side $name: dem $kind, exit $status, $((SECONDS - start)) s"
    touch "$work/$side/$name.done"
}

# A file with its wall times blanked, on stdout.
normalized() {
    local file="$1"
    case "$(basename "$file")" in
        summary.txt|*.stdout) sed -E 's/^(.*wall time: )[0-9.e+-]+( s.*)$/\1…\2/' "$file" ;;
        results.csv)
            # `…,wall_s,status` ends every row (a quoted cell may hold commas: counted from the end).
            awk -F, 'NR == 1 { w = ($(NF - 1) == "wall_s") } { if (w) $(NF - 1) = "…"; print }' OFS=, "$file" ;;
        [0-9][0-9][0-9].ron) sed -E 's/wall_seconds: ?[0-9.e+-]+/wall_seconds:…/' "$file" ;;
        *) cat "$file" ;;
    esac
}

# The charts of sweep file $1 drawn against wall times (`wall_s` named after their `file:`), one a line.
timed_charts() {
    awk '/file: "/ { match($0, /file: "[^"]*"/); f = substr($0, RSTART + 7, RLENGTH - 8) }
         /"wall_s"/ { if (f != "") print f ".svg" }' "$1" | sort -u
}

compare_one() {
    local name="$1" config="$2" a="$work/old/out" b="$work/new/out" differ=0 list_a list_b chart
    list_a="$(cd "$a" && find "$name" "$name.stdout" "$name.status" -type f ! -name '.*' | sort)"
    list_b="$(cd "$b" && find "$name" "$name.stdout" "$name.status" -type f ! -name '.*' | sort)"
    if [[ $legacy == 0 ]]; then
        list_a="$(grep -v '/snapshots/' <<<"$list_a" || true)"
        list_b="$(grep -v '/snapshots/' <<<"$list_b" || true)"
    fi
    for chart in $(timed_charts "$config"); do
        list_a="$(grep -v -x -F "$name/$chart" <<<"$list_a" || true)"
        list_b="$(grep -v -x -F "$name/$chart" <<<"$list_b" || true)"
    done
    if [[ "$list_a" != "$list_b" ]]; then
        echo "  DIFFERENT FILES in $name:"; diff <(echo "$list_a") <(echo "$list_b") | sed 's/^/    /' || true
        differ=1
    fi
    local count=0
    while IFS= read -r file; do
        [[ -n "$file" && -f "$b/$file" ]] || continue
        count=$((count + 1))
        if ! cmp -s <(normalized "$a/$file") <(normalized "$b/$file"); then
            echo "  DIFFERENT: $file"; differ=1
        fi
    done <<<"$list_a"
    echo "  $name: $count files compared, $([[ $differ == 0 ]] && echo same || echo DIFFERENT)"
    return $differ
}

echo "old: ${old:-(not run)}, new: ${new:-(not run)}, RAYON_NUM_THREADS=$RAYON_NUM_THREADS"
failed=0
for config in "${configs[@]}"; do
    config="$(cd "$(dirname "$config")" && pwd)/$(basename "$config")"
    [[ "$only" == new ]] || run_one old "$config" "$old"
    [[ "$only" == old ]] || run_one new "$config" "$new"
    [[ -n "$only" ]] || compare_one "$(basename "$config" .ron)" "$config" || failed=$((failed + 1))
done
[[ -z "$only" ]] || exit 0
if [[ $failed == 0 ]]; then
    echo "same outputs: all ${#configs[@]} configs"
else
    echo "$failed of ${#configs[@]} configs differ"
    exit 1
fi
