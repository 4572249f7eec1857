#!/usr/bin/env bash
# An experiment as a Slurm job array: N shard tasks (aspomdp run --shard K/N), then one merge
# job that starts when all of them succeeded (aspomdp merge).
#
# Usage: scripts/slurm-array.sh submit CONFIG N OUT [run options...]   (on the login node)
#        scripts/slurm-array.sh shard  CONFIG N OUT [run options...]   (what each array task runs)
#        scripts/slurm-array.sh merge  CONFIG N OUT [run options...]   (what the merge job runs)
# Example: scripts/slurm-array.sh submit configs/fig8.json 16 /scratch/results --threads 8
# Pass sbatch options (partition, time, cpus) through SBATCH_* variables or #SBATCH lines of
# your own wrapper; ASPOMDP names the binary (default: build/experiments/aspomdp of this tree).
# OUT must be on a filesystem every node sees. Run the shard step by hand to test the recipe:
#   for k in 0 1 2; do SLURM_ARRAY_TASK_ID=$k scripts/slurm-array.sh shard CFG 3 OUT; done
#   scripts/slurm-array.sh merge CFG 3 OUT
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
aspomdp="${ASPOMDP:-$here/build/experiments/aspomdp}"
if (($# < 4)); then sed -n '2,14p' "$0" >&2; exit 2; fi
step="$1" config="$2" shards="$3" out="$4"
shift 4
if ! [[ "$shards" =~ ^[1-9][0-9]*$ ]]; then echo "slurm-array.sh: N must be a positive whole number, got '$shards'" >&2; exit 2; fi

# The experiment's name (its folder under OUT), following "extends" to the file that sets it.
experiment_name() {
  /usr/bin/python3 - "$1" <<'PY'
import json, os, sys
path = sys.argv[1]
for _ in range(9):
    document = json.load(open(path))
    if "experiment" in document:
        print(document["experiment"]); break
    path = os.path.join(os.path.dirname(path), document["extends"])
PY
}

case "$step" in
  submit)
    array_id=$(sbatch --parsable --array=0-$((shards - 1)) --job-name=aspomdp-shards \
      "$0" shard "$config" "$shards" "$out" "$@")
    sbatch --parsable --dependency=afterok:"${array_id%%;*}" --job-name=aspomdp-merge \
      "$0" merge "$config" "$shards" "$out" "$@"
    ;;
  shard)
    : "${SLURM_ARRAY_TASK_ID:?shard: run as a Slurm array task (or set SLURM_ARRAY_TASK_ID)}"
    exec "$aspomdp" run "$config" --shard "$SLURM_ARRAY_TASK_ID/$shards" --out "$out" --quiet "$@"
    ;;
  merge)
    exec "$aspomdp" merge "$out/$(experiment_name "$config")" --config "$config"
    ;;
  *) echo "slurm-array.sh: unknown step '$step' (submit, shard or merge)" >&2; exit 2 ;;
esac
