#!/usr/bin/env bash
# The MPI check of CI: `dem` built with `--features mpi` runs each scene of tests/mpi/ (shear flows) and
# tests/mpi/scenes/ (general scenes with walls and gravity) on 1 rank (no launcher), and under `mpirun -np 1`,
# `-np 2` and `-np 3` (oversubscribed); every output file (stress.csv or energy.csv and walls.csv, the charts,
# summary.txt but its wall-time line, the snapshots, the whole state in checkpoint.ron) must be the same byte
# for byte. Then a checkpoint written on 3 ranks (of a shear flow, of each general scene) is resumed on 2 and on 1, and must give the
# uninterrupted run's files; `dem bench` on 2 and 3 ranks ends in the one-rank state; a cube cut as a grid
# of 3 x 2 ranks gives the one-rank files and resumes on 4; and a job whose rank 1
# is killed ends, leaves no result, and resumes from its last checkpoint to the uninterrupted run's files.
# Needs Open MPI (Debian: libopenmpi-dev openmpi-bin libclang-dev).
#
#   [DEM_WITHOUT_MPI=BIN] scripts/mpi_check.sh [--work DIR]
set -euo pipefail
repo="$(cd "$(dirname "$0")/.." && pwd)"
target="${CARGO_TARGET_DIR:-$repo/target}"
work="$target/mpi-check"
[[ "${1:-}" == "--work" ]] && work="$2"
rm -rf "$work" && mkdir -p "$work"
cd "$repo"
# Built as the test command builds (the workspace with its tests, so with the same features of every
# dependency): after `cargo test --workspace` only rsmpi, dem-mpi and dem-cli are compiled again.
cargo build --locked --workspace --tests --features dem-cli/mpi
dem="$target/debug/dem"
# Open MPI refuses root unless told; more ranks than cores need --oversubscribe.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
export RAYON_NUM_THREADS=1
mpi() { local n="$1"; shift; mpirun --oversubscribe -np "$n" "$@"; }
same() { # same DIR_A DIR_B: every file of A is in B with the same bytes (summary.txt without wall time)
    local a="$1" b="$2" failed=0
    while IFS= read -r file; do
        if [[ "$file" == */summary.txt ]]; then
            cmp -s <(grep -v "wall time" "$a/$file") <(grep -v "wall time" "$b/$file") || { echo "differs: $b/$file"; failed=1; }
        elif [[ "$file" != *manifest* && "$file" != *.lock ]]; then
            cmp -s "$a/$file" "$b/$file" || { echo "differs: $b/$file"; failed=1; }
        fi
    done < <(cd "$a" && find . -type f | sort)
    return $failed
}
status=0
for scene in tests/mpi/*.ron; do
    name="$(basename "$scene" .ron)"
    echo "== $name"
    mkdir -p "$work/$name"
    "$dem" run "$scene" --out "$work/$name/alone" --checkpoint-every 4 --snapshot-every 5 > "$work/$name/alone.out"
    for n in 1 2 3; do
        mpi "$n" "$dem" run "$scene" --out "$work/$name/np$n" --checkpoint-every 4 --snapshot-every 5 > "$work/$name/np$n.out"
        if same "$work/$name/alone" "$work/$name/np$n"; then echo "   $n ranks: the same files"; else status=1; fi
    done
    # A checkpoint of 3 ranks (the last one written, at sample 20 of 21) resumed on 2 ranks and on 1.
    for n in 2 1; do
        cp -r "$work/$name/np3" "$work/$name/resume$n"
        rm -f "$work/$name/resume$n"/*.lock
        mpi "$n" "$dem" run --resume "$work/$name/resume$n/checkpoint.ron" > "$work/$name/resume$n.out"
        if same "$work/$name/alone" "$work/$name/resume$n"; then echo "   3-rank checkpoint resumed on $n: the same files"; else status=1; fi
    done
done
# General scenes (walls fixed, moving and meshed, gravity, open and periodic axes, rigid beside flexible
# rods): every file of `mpirun -np 1, 2, 3` is the one-rank run's, checkpoints included; the last
# checkpoint of 3 ranks resumed on 2 and on 1 writes the same files.
for scene in tests/mpi/scenes/*.ron; do
    name="$(basename "$scene" .ron)"
    echo "== $name"
    mkdir -p "$work/$name"
    options=(--checkpoint-every 4 --snapshot-every 5)
    "$dem" run "$scene" --out "$work/$name/alone" "${options[@]}" > "$work/$name/alone.out" 2> "$work/$name/alone.err"
    for n in 1 2 3; do
        mpi "$n" "$dem" run "$scene" --out "$work/$name/np$n" "${options[@]}" > "$work/$name/np$n.out" 2> "$work/$name/np$n.err" \
            || { cat "$work/$name/np$n.err"; status=1; continue; }
        if same "$work/$name/alone" "$work/$name/np$n"; then echo "   $n ranks: the same files"; else status=1; fi
    done
    [[ -f "$work/$name/np3/checkpoint.ron" ]] || { echo "$name: no checkpoint written"; status=1; continue; }
    for n in 2 1; do
        cp -r "$work/$name/np3" "$work/$name/resume$n"
        rm -f "$work/$name/resume$n"/*.lock
        mpi "$n" "$dem" run --resume "$work/$name/resume$n/checkpoint.ron" > "$work/$name/resume$n.out" 2> "$work/$name/resume$n.err" \
            || { cat "$work/$name/resume$n.err"; status=1; continue; }
        if same "$work/$name/alone" "$work/$name/resume$n"; then echo "   3-rank checkpoint resumed on $n: the same files"; else status=1; fi
    done
done
# `dem bench` under mpirun: the decomposed run ends in the final state of the one-rank run, and each rank's
# phases and traffic are printed.
echo "== dem bench"
digest() { grep -oE "final state digest [0-9a-f]+" || true; }
alone="$("$dem" bench tests/mpi/shear_rods.ron --steps 30 --warmup 5 --threads 1 | digest)"
for n in 2 3; do
    got="$(mpi "$n" "$dem" bench tests/mpi/shear_rods.ron --steps 30 --warmup 5 --threads 1 | tee "$work/bench$n.out" | digest)"
    if [[ -n "$alone" && "$got" == "$alone" ]] && grep -q "on $n ranks" "$work/bench$n.out"; then
        echo "   $n ranks: the same final state, per-rank figures printed"
    else
        echo "dem bench on $n ranks: '$got' against '$alone' alone"; status=1
    fi
done
# A grid of ranks: a cube's shear flow on 6 ranks is cut 3 x 2 across y and z (six slabs would have more
# boundary); its files are the one-rank run's, and its checkpoint resumes on 4 ranks (slabs) to the same files.
echo "== a grid of ranks"
cube=tests/mpi/grid/shear_cube.ron
mkdir -p "$work/grid"
"$dem" run "$cube" --out "$work/grid/alone" --checkpoint-every 4 --snapshot-every 5 > /dev/null 2>&1
mpi 6 "$dem" run "$cube" --out "$work/grid/np6" --checkpoint-every 4 --snapshot-every 5 > /dev/null 2> "$work/grid/np6.err" \
    || { cat "$work/grid/np6.err"; status=1; }
if same "$work/grid/alone" "$work/grid/np6"; then echo "   6 ranks (y 3 x z 2): the same files"; else status=1; fi
cp -r "$work/grid/np6" "$work/grid/resume4"
rm -f "$work/grid/resume4"/*.lock
mpi 4 "$dem" run --resume "$work/grid/resume4/checkpoint.ron" > /dev/null 2> "$work/grid/resume4.err" \
    || { cat "$work/grid/resume4.err"; status=1; }
if same "$work/grid/alone" "$work/grid/resume4"; then echo "   its checkpoint resumed on 4 ranks: the same files"; else status=1; fi
got="$(mpi 6 "$dem" bench "$cube" --steps 30 --warmup 5 --threads 1 | tee "$work/bench-grid.out" | digest)"
alone="$("$dem" bench "$cube" --steps 30 --warmup 5 --threads 1 | digest)"
if [[ -n "$alone" && "$got" == "$alone" ]] && grep -q "on 6 ranks (cut y 3 x z 2)" "$work/bench-grid.out"; then
    echo "   dem bench on 6 ranks: the grid printed, the same final state"
else
    echo "dem bench on 6 ranks: '$got' against '$alone' alone"; cat "$work/bench-grid.out"; status=1
fi
# A rank that dies (SIGKILL to rank 1, mid-run) ends the job, the launcher naming that rank; the run leaves
# no result file, and its last checkpoint resumes on one rank to the uninterrupted run's files.
echo "== a rank that dies"
long="$work/long_shear.ron"
sed 's/total_strain: 0.2,/total_strain: 2.0,/' tests/mpi/shear_rods.ron > "$long"
"$dem" run "$long" --out "$work/long-alone" --checkpoint-every 4 --snapshot-every 0 > /dev/null 2>&1
rank_pid() { # the process of rank $1 of the run of $long
    local p
    for p in $(pgrep -f -- "run $long --out $work/killed"); do
        tr '\0' '\n' < "/proc/$p/environ" 2> /dev/null | grep -qx "OMPI_COMM_WORLD_RANK=$1" && echo "$p"
    done
    return 0
}
mpi 2 "$dem" run "$long" --out "$work/killed" --checkpoint-every 4 --snapshot-every 0 > "$work/killed.out" 2> "$work/killed.err" &
launcher=$!
victim=""
for _ in $(seq 200); do victim="$(rank_pid 1)"; [[ -n "$victim" ]] && break; sleep 0.05; done
# Killed once a checkpoint is on disk (the first comes after 4 samples, a few hundredths of the run).
for _ in $(seq 200); do [[ -f "$work/killed/checkpoint.ron" ]] && break; sleep 0.05; done
[[ -n "$victim" ]] && kill -9 "$victim"
if wait "$launcher"; then
    echo "the job went on after its rank 1 was killed"; status=1
elif [[ -z "$victim" ]] || ! grep -q "rank 1" "$work/killed.err"; then
    echo "rank 1 was not found, or the launcher did not name it:"; cat "$work/killed.err"; status=1
elif [[ -e "$work/killed/stress.csv" || -e "$work/killed/summary.txt" ]]; then
    echo "the killed job left result files"; status=1
else
    rm -f "$work/killed"/*.lock
    "$dem" run --resume "$work/killed/checkpoint.ron" > /dev/null 2> "$work/killed-resume.err" || { cat "$work/killed-resume.err"; status=1; }
    if same "$work/long-alone" "$work/killed"; then
        echo "   rank 1 killed: the job ended naming it, no result written, its checkpoint resumed to the same files"
    else
        status=1
    fi
fi
# A binary built without MPI refuses a launch on several ranks: DEM_WITHOUT_MPI if given (CI passes the one
# its test command built, saving a rebuild of the whole chain with the other feature set), else built here.
plain="${DEM_WITHOUT_MPI:-}"
if [[ -z "$plain" ]]; then
    cargo build --locked -p dem-cli
    plain="$target/debug/dem"
fi
if mpi 2 "$plain" run tests/mpi/shear_rods.ron --out "$work/refused" 2> "$work/refused.err"; then
    echo "a dem without MPI ran on 2 ranks"; status=1
elif grep -q "built without MPI" "$work/refused.err"; then
    echo "== without MPI: a launch on 2 ranks is refused"
else
    cat "$work/refused.err"; status=1
fi
exit $status
