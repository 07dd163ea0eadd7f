#!/usr/bin/env bash
# Strong and weak scaling beside LAMMPS (benches/scaling/README.md): for each round, LAMMPS then `dem`, one
# run right after the other, on 1 and 2 ranks (one thread each), for the 12k bench scenes and their 100k and
# 200k versions. Prints one line per run: `round tool scene ranks ms_per_step`.
#
#   DEM=target/release/dem LAMMPS_VENV=../lammps-venv benches/scaling/run.sh [ROUNDS] [STEPS_12K] [STEPS_BIG]
#
# DEM: a `dem` built with `--features mpi`; LAMMPS_VENV: the virtual environment of benches/lammps/README.md
# (its own MPI, MPICH, starts LAMMPS; Open MPI starts `dem`).
# The LAMMPS data files are written into $WORK (default target/scaling) by gen_rods_box.py on first use.
set -euo pipefail
repo="$(cd "$(dirname "$0")/../.." && pwd)"
rounds="${1:-2}" steps12="${2:-3000}" steps_big="${3:-300}"
dem="${DEM:-$repo/target/release/dem}"
venv="${LAMMPS_VENV:?the LAMMPS virtual environment (benches/lammps/README.md)}"
work="${WORK:-$repo/target/scaling}"
lmp="$(ls "$venv"/lib/python3*/site-packages/lammps/lmp)"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMP_NUM_THREADS=1 RAYON_NUM_THREADS=1
# LAMMPS's data: 2000 rods (12k), 16667 (100k), 33333 (200k), seed 1, in the cubes of the dem scenes.
for size in 12k:2000 100k:16667 200k:33333; do
    name="${size%%:*}" rods="${size##*:}"
    mkdir -p "$work/$name"
    if [[ ! -f "$work/$name/rods_bpm.data" ]]; then
        (cd "$work/$name" && python3 "$repo/benches/lammps/gen_rods_box.py" "$rods" > /dev/null)
    fi
    cp "$repo/benches/lammps/in.shear_bench" "$work/$name/"
done
lammps() { # lammps SIZE MODE RANKS STEPS -> ms/step of the timed run
    local dir="$work/$1" log="$work/$1/$2-$3.log"
    (cd "$dir" && LD_LIBRARY_PATH="$venv/lib" "$venv/bin/mpirun" -np "$3" "$lmp" -in in.shear_bench \
        -var mode "$2" -var nsteps "$4" -log "$log" -screen none)
    grep "^Loop time" "$log" | tail -n 1 | awk -v n="$4" '{printf "%.3f", $4 / n * 1000}'
}
dem_bench() { # dem_bench SCENE RANKS STEPS -> ms/step (the whole run's)
    local out
    if [[ "$2" == 1 ]]; then
        out="$("$dem" bench "$1" --steps "$3" --warmup 100 --threads 1)"
    else
        out="$(mpirun --oversubscribe -np "$2" "$dem" bench "$1" --steps "$3" --warmup 100 --threads 1)"
    fi
    echo "$out" >> "$work/dem.log"
    echo "$out" | grep -oE "[0-9.]+ ms/step" | head -n 1 | awk '{print $1}'
}
scenes=(
    "12k bonded configs/bench_shear_rods.ron $steps12"
    "12k free configs/bench_shear_spheres.ron $steps12"
    "100k bonded benches/scaling/shear_rods_100k.ron $steps_big"
    "200k bonded benches/scaling/shear_rods_200k.ron $steps_big"
    "200k free benches/scaling/shear_spheres_200k.ron $steps_big"
)
cd "$repo"
for round in $(seq "$rounds"); do
    for entry in "${scenes[@]}"; do
        read -r size mode scene steps <<< "$entry"
        for ranks in 1 2; do
            [[ "$size" == 100k && "$ranks" == 2 ]] && continue # the weak-scaling base: one rank only
            echo "$round lammps $size-$mode $ranks $(lammps "$size" "$mode" "$ranks" "$steps")"
            echo "$round dem $size-$mode $ranks $(dem_bench "$scene" "$ranks" "$steps")"
        done
    done
done
