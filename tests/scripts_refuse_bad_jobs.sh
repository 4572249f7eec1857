#!/bin/sh
# scripts/build and scripts/test refuse a --jobs (or ASPOMDP_JOBS) that is not a positive whole
# number: exit 2 and one line naming the option, before anything is configured or built.
# Usage: scripts_refuse_bad_jobs.sh SOURCE_DIR
set -u
err=$(mktemp)
trap 'rm -f "$err"' EXIT
for script in build test; do
  for bad in "--jobs 0" "--jobs x" "--jobs"; do
    # shellcheck disable=SC2086  # $bad is the option and its value
    "$1/scripts/$script" $bad 2>"$err"
    status=$?
    [ "$status" -eq 2 ] || { echo "$script $bad: exit $status, expected 2"; exit 1; }
    grep -q "^$script: --jobs" "$err" || { echo "$script $bad: said '$(cat "$err")'"; exit 1; }
  done
  ASPOMDP_JOBS=-3 "$1/scripts/$script" 2>"$err"
  status=$?
  [ "$status" -eq 2 ] || { echo "ASPOMDP_JOBS=-3 $script: exit $status, expected 2"; exit 1; }
  grep -q "got '-3'" "$err" || { echo "ASPOMDP_JOBS=-3 $script: said '$(cat "$err")'"; exit 1; }
done
echo "build and test refuse every bad --jobs"
