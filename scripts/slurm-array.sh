#!/usr/bin/env bash
# An experiment as a Slurm job array: N shard tasks (aspomdp run --shard K/N --resume), then one
# merge job that starts when all of them succeeded (aspomdp merge).
#
# Usage: scripts/slurm-array.sh submit CONFIG N OUT [run options...]   (on the login node)
#        scripts/slurm-array.sh shard  CONFIG N OUT [run options...]   (what each array task runs)
#        scripts/slurm-array.sh merge  CONFIG N OUT [run options...]   (what the merge job runs)
# Example: scripts/slurm-array.sh submit configs/fig8.json 16 /scratch/results --threads 8
#
# The binary: $ASPOMDP if set, else the aspomdp beside this script (cmake --install puts the
# script beside it as P/bin/aspomdp-slurm-array), else `aspomdp` on PATH, else this tree's
# build/experiments/aspomdp. submit resolves it once, with CONFIG and OUT made absolute, and
# exports ASPOMDP to the jobs: sbatch runs a copy of this script from its spool folder, where
# nothing can be found relative to the script. OUT must be on a filesystem every node sees.
# Every shard task passes --resume, so a requeued or timed-out task continues its checkpoint.
# The #SBATCH lines below are the array tasks' defaults; sbatch options given on the command
# line or in SBATCH_* variables override them (the merge job asks for one CPU).
# Test the recipe without Slurm:
#   for k in 0 1 2; do SLURM_ARRAY_TASK_ID=$k scripts/slurm-array.sh shard CFG 3 OUT; done
#   scripts/slurm-array.sh merge CFG 3 OUT
#
# A paper experiment's whole run takes at most 131 s on 2 threads (ablation_pouct_office;
# results/*/run.json) and memory stays under 50 MB at 2e5 trials: one task of 8 CPUs, 2 GB and
# an hour leaves room for ten times the paper's trials in one shard.
#SBATCH --cpus-per-task=8
#SBATCH --mem=2G
#SBATCH --time=01:00:00
set -euo pipefail
usage() { sed -n '2,24p' "${BASH_SOURCE[0]}" >&2; exit 2; }
if (($# < 4)); then usage; fi
step="$1" config="$2" shards="$3" out="$4"
shift 4
if ! [[ "$shards" =~ ^[1-9][0-9]*$ ]]; then echo "slurm-array.sh: N must be a positive whole number, got '$shards'" >&2; exit 2; fi

find_aspomdp() {
  if [[ -n "${ASPOMDP:-}" ]]; then
    [[ -x "$ASPOMDP" ]] || { echo "slurm-array.sh: ASPOMDP=$ASPOMDP is not an executable" >&2; exit 2; }
    echo "$ASPOMDP"
  elif [[ -x "$(dirname "${BASH_SOURCE[0]}")/aspomdp" ]]; then  # installed: P/bin/aspomdp-slurm-array
    realpath "$(dirname "${BASH_SOURCE[0]}")/aspomdp"
  elif command -v aspomdp >/dev/null; then
    command -v aspomdp
  else
    local tree
    tree="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)/build/experiments/aspomdp"
    [[ -x "$tree" ]] || { echo "slurm-array.sh: no aspomdp binary: set ASPOMDP, put aspomdp on PATH, or build this tree (scripts/build)" >&2; exit 2; }
    echo "$tree"
  fi
}

case "$step" in
  submit)
    aspomdp="$(find_aspomdp)"
    [[ -f "$config" ]] || { echo "slurm-array.sh: $config: no such file" >&2; exit 2; }
    config="$(realpath "$config")"
    mkdir -p "$out"
    out="$(realpath "$out")"
    array_id=$(sbatch --parsable --array=0-$((shards - 1)) --job-name=aspomdp-shards \
      --export=ALL,ASPOMDP="$aspomdp" "$0" shard "$config" "$shards" "$out" "$@")
    sbatch --parsable --dependency=afterok:"${array_id%%;*}" --job-name=aspomdp-merge \
      --cpus-per-task=1 --export=ALL,ASPOMDP="$aspomdp" "$0" merge "$config" "$shards" "$out" "$@"
    ;;
  shard)
    : "${SLURM_ARRAY_TASK_ID:?shard: run as a Slurm array task (or set SLURM_ARRAY_TASK_ID)}"
    aspomdp="$(find_aspomdp)"
    exec "$aspomdp" run "$config" --shard "$SLURM_ARRAY_TASK_ID/$shards" --out "$out" \
      --resume --quiet "$@"
    ;;
  merge)
    aspomdp="$(find_aspomdp)"
    # merge finds OUT/<experiment> itself from the config, and checks the config as run does.
    exec "$aspomdp" merge "$out" --config "$config"
    ;;
  *) echo "slurm-array.sh: unknown step '$step' (submit, shard or merge)" >&2; exit 2 ;;
esac
