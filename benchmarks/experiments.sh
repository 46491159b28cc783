#!/usr/bin/env bash
# The committed sweeps of benchmarks/results/experiments/, in the order they were run.
# Each command resumes its folder: rerun this script after an interruption to continue.
# Run from the repository root: bash benchmarks/experiments.sh [NAME ...] (default: all).
set -euo pipefail
cd "$(dirname "$0")/.."
R=benchmarks/results/experiments
declare -A SWEEPS=(
  [exp1_mpc_fast_default]="setpoints --controller mpc --strategy fast --preset default --out $R/exp1_mpc_fast_default"
  [exp1_mpc_baseline_default]="setpoints --controller mpc --strategy baseline --preset default --out $R/exp1_mpc_baseline_default"
  [exp1_pmpc_fast_default]="setpoints --controller pmpc --strategy fast --preset default --out $R/exp1_pmpc_fast_default"
  [paths]="paths --controller mpc,pmpc --strategy fast --out $R/paths"
  [beta_pmpc]="setpoints --controller pmpc --config rotated --horizon 20 --factor 4 --beta 0.8,1.0,1.2,1.4 --out $R/beta_pmpc"
  [exp1_mpc_fast_report]="setpoints --controller mpc --strategy fast --preset report --out $R/exp1_mpc_fast_report"
  [exp1_pmpc_baseline_default]="setpoints --controller pmpc --strategy baseline --preset default --out $R/exp1_pmpc_baseline_default"
)
ORDER=(exp1_mpc_fast_default exp1_pmpc_fast_default paths beta_pmpc exp1_mpc_fast_report
       exp1_mpc_baseline_default exp1_pmpc_baseline_default)
for name in "${@:-${ORDER[@]}}"; do
  echo "== $name: pacro sweep ${SWEEPS[$name]}" >&2
  # shellcheck disable=SC2086
  pacro sweep ${SWEEPS[$name]} --no-progress
done
