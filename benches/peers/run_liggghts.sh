#!/bin/sh
# LIGGGHTS-PUBLIC 3.8 on the ballast bench sphere bed, 2 MPI ranks; prints the time per step.
#
#   benches/peers/run_liggghts.sh [steps] [bin|multi] [settle_steps]
#
# Checks that LIGGGHTS computed the sphere pairs: it prints the neighbour pairs and contacts
# LIGGGHTS reports and fails when there are none. With `multi`, LIGGGHTS-PUBLIC 3.8 builds an
# empty neighbour list for this one-type granular deck ("Total # of neighbors = 0", no contacts,
# the bed falls through itself): its timing then measures no pair work at all. Use `bin`.
#
# settle_steps (default 4000) picks the bed as `shear bench --settle-steps` does: 24000 gives
# the loaded bed (0.84 contacts per sphere against 0.14).
#
# Needs `liggghts` and `mpirun` (Debian: apt-get install liggghts openmpi-bin) and a release
# build of `shear` (CARGO_TARGET_DIR honoured). Writes the bed with `shear bench --write-lammps`
# when target/bench-bed-spheres-100000.data is missing (the settled bed is cached there too).
set -eu
steps=${1:-200}
nstyle=${2:-bin}
settle=${3:-4000}
root=$(cd "$(dirname "$0")/../.." && pwd)
cd "$root"
shear=${CARGO_TARGET_DIR:-target}/release/shear
if [ "$settle" = 4000 ]; then
    data=target/bench-bed-spheres-100000.data
else
    data=target/bench-bed-spheres-100000-s$settle.data
fi
out=$("$shear" bench --clumps 0 --steps 0 --settle-steps "$settle" --write-lammps "$data")
dt=$(printf '%s\n' "$out" | sed -n 's/.*LIGGGHTS_DT=//p')
skin=$(printf '%s\n' "$out" | sed -n 's/.*skin \([0-9.e+-]*\) m.*/\1/p')
echo "bed: $data, dt = $dt s, skin = $skin m, $steps steps, neighbor $nstyle, 2 MPI ranks"
log=target/liggghts-bed.log
mpirun -np 2 --allow-run-as-root --oversubscribe liggghts -echo none -screen none \
    -log "$log" -in benches/peers/liggghts_bed.in \
    -var data "$data" -var dt "$dt" -var skin "$skin" -var steps "$steps" -var nstyle "$nstyle"
# The second "Loop time" is the timed run.
loop=$(grep "^Loop time" "$log" | tail -1)
echo "$loop"
neigh=$(grep "^Total # of neighbors" "$log" | tail -1 | awk '{print $NF}')
contacts=$(awk '/^ +Step +Atoms/ {getline; c=$4} END {print c}' "$log")
echo "LIGGGHTS: $neigh neighbour pairs, $((contacts / 2)) touching sphere pairs at the start of the timed steps"
if [ "${neigh:-0}" -eq 0 ]; then
    echo "LIGGGHTS built no neighbour pairs (neighbor style $nstyle): its time measures no pair work" >&2
    exit 1
fi
printf '%s\n' "$loop" | awk '{t=$4; n=$9; a=$12; printf "LIGGGHTS 2 ranks: %.4f s per step, %.3e sphere-steps/s (%.1f ns per sphere-step)\n", t/n, a*n/t, 1e9*t/(n*a)}'
