#!/usr/bin/env bash
# The committed sweeps of benchmarks/results/experiments/ (and robustness/), one command each.
# Each command resumes its folder: rerun after an interruption to continue; delete a folder to
# redo it from scratch. Run from anywhere: bash benchmarks/experiments.sh [NAME ...] (default:
# all, cheapest first), then the claims page is rebuilt from every folder.
set -euo pipefail
cd "$(dirname "$0")/.."
R=benchmarks/results/experiments
# The fast strategy's experiment-1 grids (their deadline misses are a goal) and the paths run one at
# a time on the last core (--workers 1): a run sharing the machine with another is preempted by the
# OS, and two at a time the paths' solves at their iteration cap missed hundreds of deadlines.
declare -A SWEEPS=(
  [exp1_mpc_fast_default]="setpoints --controller mpc --workers 1 --out $R/exp1_mpc_fast_default"
  [exp1_pmpc_fast_default]="setpoints --controller pmpc --workers 1 --out $R/exp1_pmpc_fast_default"
  [paths]="paths --workers 1 --out $R/paths"
  [beta_pmpc]="setpoints --controller pmpc --config rotated --horizon 20 --factor 4 --beta 0.8,1.0,1.2,1.4 --out $R/beta_pmpc"
  [exp1_mpc_fast_report]="setpoints --controller mpc --preset report --out $R/exp1_mpc_fast_report"
  [exp1_mpc_baseline_default]="setpoints --controller mpc --strategy baseline --out $R/exp1_mpc_baseline_default"
  [exp1_pmpc_baseline_default]="setpoints --controller pmpc --strategy baseline --out $R/exp1_pmpc_baseline_default"
  [robustness]="robustness --out benchmarks/results/robustness"
  # The held-out grid (18 seeded random setpoints, H 10/20, f 2/4, MPC and PMPC), both
  # strategies under the same protocol: one run at a time on the last core.
  [holdout_fast]="setpoints --grid holdout --controller mpc,pmpc --workers 1 --out $R/holdout_fast"
  [holdout_baseline]="setpoints --grid holdout --controller mpc,pmpc --strategy baseline --workers 1 --out $R/holdout_baseline"
)
ORDER=(exp1_mpc_fast_default exp1_pmpc_fast_default paths beta_pmpc exp1_mpc_fast_report
       exp1_mpc_baseline_default exp1_pmpc_baseline_default robustness holdout_fast
       holdout_baseline)
for name in "${@:-${ORDER[@]}}"; do
  echo "== $name: pacro sweep ${SWEEPS[$name]}" >&2
  # shellcheck disable=SC2086
  pacro sweep ${SWEEPS[$name]} --no-progress
done
pacro sweep claims "$R"
# The default strategy against the report's, cell by cell (FOLDER/comparison.md).
for c in mpc pmpc; do
  if [ -d "$R/exp1_${c}_fast_default/records" ] && [ -d "$R/exp1_${c}_baseline_default/records" ]; then
    pacro sweep compare "$R/exp1_${c}_fast_default" "$R/exp1_${c}_baseline_default"
  fi
done
if [ -d "$R/holdout_fast/records" ] && [ -d "$R/holdout_baseline/records" ]; then
  pacro sweep compare "$R/holdout_fast" "$R/holdout_baseline"
fi
