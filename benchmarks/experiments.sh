#!/usr/bin/env bash
# The committed sweeps of benchmarks/results/experiments/, one command each, all made by one code
# version (each folder's report.md names it; a sweep refuses records of another version).
# Each command resumes its folder: rerun after an interruption to continue; delete a folder to
# redo it from scratch. Run from anywhere: bash benchmarks/experiments.sh [NAME ...] (default:
# all, in ORDER), then the claims page is rebuilt from every folder.
# bash benchmarks/experiments.sh --pages rebuilds the pages only (claims, figures, comparisons)
# from the records as they are, running nothing.
#
# Protocol (the same for every sweep, fast and baseline alike): two runs at a time on this
# 2-core machine, each pinned to its own core (two sweeps of one worker each, CORE=0 and the
# default last core, or one sweep of --workers 2), no selective re-timing: deadline misses are
# reported as measured, with each run's host probe. By default a sweep runs one run at a time
# on the last core; CORE=0 bash benchmarks/experiments.sh NAME runs a second one beside it.
set -euo pipefail
cd "$(dirname "$0")/.."
R=benchmarks/results/experiments
CORE=${CORE:-$(( $(nproc) - 1 ))}
declare -A SWEEPS=(
  # Experiment 1 (the report's grid), exact state.
  [exp1_mpc_fast_default]="setpoints --controller mpc --out $R/exp1_mpc_fast_default"
  [exp1_pmpc_fast_default]="setpoints --controller pmpc --out $R/exp1_pmpc_fast_default"
  # The report's beta study, on pacro's PMPC and on the report's formulation.
  [beta_pmpc]="setpoints --controller pmpc --config rotated --horizon 20 --factor 4 --beta 0.8,1.0,1.2,1.4 --pmpc-formulation pacro,report --out $R/beta_pmpc"
  # The held-out grid: per configuration 18 seeded reachable setpoints, H 10/20, f 2/4.
  [holdout_fast]="setpoints --grid holdout --controller mpc,pmpc --out $R/holdout_fast"
  # Outcomes under noise: experiment 1's f = 4 cells (where every fall is), K = 3 replicas.
  [exp1_mpc_fast_replicas_f4]="setpoints --controller mpc --factor 4 --replicas 3 --out $R/exp1_mpc_fast_replicas_f4"
  [exp1_pmpc_fast_replicas_f4]="setpoints --controller pmpc --factor 4 --replicas 3 --out $R/exp1_pmpc_fast_replicas_f4"
  # The baseline on the cells where the fast strategy fell on experiment 1 (a slice of the
  # baseline grids below, which it then duplicates).
  [exp1_pmpc_baseline_fast_fall_cells]="setpoints --controller pmpc --strategy baseline --config standard --horizon 20 --factor 4 --out $R/exp1_pmpc_baseline_fast_fall_cells"
  [exp1_mpc_baseline_fast_fall_cells]="setpoints --controller mpc --strategy baseline --config standard --horizon 5,10 --factor 4 --out $R/exp1_mpc_baseline_fast_fall_cells"
  # Not yet regenerated on the current model (hours each on 2 cores; see
  # benchmarks/results/previous_model/): the baseline strategy and the closest replication.
  [exp1_mpc_baseline_default]="setpoints --controller mpc --strategy baseline --out $R/exp1_mpc_baseline_default"
  [exp1_pmpc_baseline_default]="setpoints --controller pmpc --strategy baseline --out $R/exp1_pmpc_baseline_default"
  [exp1_mpc_baseline_replicas_f4]="setpoints --controller mpc --strategy baseline --factor 4 --replicas 3 --out $R/exp1_mpc_baseline_replicas_f4"
  [exp1_pmpc_baseline_replicas_f4]="setpoints --controller pmpc --strategy baseline --factor 4 --replicas 3 --out $R/exp1_pmpc_baseline_replicas_f4"
  [holdout_baseline]="setpoints --grid holdout --controller mpc,pmpc --strategy baseline --out $R/holdout_baseline"
  [exp1_mpc_baseline_report]="setpoints --controller mpc --strategy baseline --preset report --out $R/exp1_mpc_baseline_report"
  [exp1_pmpc_baseline_report]="setpoints --controller pmpc --strategy baseline --preset report --out $R/exp1_pmpc_baseline_report"
  [exp1_mpc_fast_report]="setpoints --controller mpc --preset report --out $R/exp1_mpc_fast_report"
  # Issue 32: the comparison with the report's way by paired sampling. Per controller 160 of
  # experiment 1's 648 cells (stratified over configuration x H x f, seed 0), the same cells
  # for both strategies; the closest replication (report preset) on the same draw; the
  # held-out grid, 144 of its 288 cells per controller (288 of 576 runs per strategy).
  [exp1_fast_sample160]="setpoints --controller mpc,pmpc --sample 160 --out $R/exp1_fast_sample160"
  [exp1_baseline_sample160]="setpoints --controller mpc,pmpc --strategy baseline --sample 160 --out $R/exp1_baseline_sample160"
  [exp1_report_fast_sample160]="setpoints --controller mpc,pmpc --preset report --sample 160 --out $R/exp1_report_fast_sample160"
  [exp1_report_baseline_sample160]="setpoints --controller mpc,pmpc --preset report --strategy baseline --sample 160 --out $R/exp1_report_baseline_sample160"
  [holdout_fast_sample144]="setpoints --grid holdout --controller mpc,pmpc --sample 144 --out $R/holdout_fast_sample144"
  [holdout_baseline_sample144]="setpoints --grid holdout --controller mpc,pmpc --strategy baseline --sample 144 --out $R/holdout_baseline_sample144"
  # Tables III and IV: the report's headline rows, each strategy and preset (the paths half
  # are the tables_iii_iv_circle and _spiral entries, into the same folder).
  [tables_iii_iv]="setpoints --task x,0.1,-1 --config rotated --horizon 20 --factor 4 --controller mpc,pmpc --strategy fast,baseline --preset default,report --out $R/tables_iii_iv"
  [tables_iii_iv_circle]="paths --shape circle --plane xz --config rotated --controller pmpc --strategy fast,baseline --preset default,report --out $R/tables_iii_iv"
  [tables_iii_iv_spiral]="paths --shape spiral --plane xy --config rotated --controller pmpc --strategy fast,baseline --preset default,report --out $R/tables_iii_iv"
  # The beta study the report's way: its PMPC formulation and solving.
  [beta_pmpc_baseline]="setpoints --controller pmpc --config rotated --horizon 20 --factor 4 --beta 0.8,1.0,1.2,1.4 --pmpc-formulation report --strategy baseline --out $R/beta_pmpc_baseline"
  # The paths (circle, spiral, figure eight in three planes), MPC and PMPC, rotated.
  [paths]="paths --config rotated --out $R/paths"
)
ORDER=(exp1_mpc_fast_default exp1_pmpc_fast_default beta_pmpc paths holdout_fast
       exp1_mpc_fast_replicas_f4 exp1_pmpc_baseline_fast_fall_cells
       exp1_mpc_baseline_fast_fall_cells exp1_pmpc_fast_replicas_f4 exp1_mpc_fast_report
       exp1_mpc_baseline_default exp1_pmpc_baseline_default exp1_mpc_baseline_replicas_f4
       exp1_pmpc_baseline_replicas_f4 holdout_baseline exp1_mpc_baseline_report
       exp1_pmpc_baseline_report exp1_fast_sample160 exp1_baseline_sample160
       exp1_report_fast_sample160 exp1_report_baseline_sample160 holdout_fast_sample144
       holdout_baseline_sample144 tables_iii_iv tables_iii_iv_circle tables_iii_iv_spiral
       beta_pmpc_baseline)
if [ "${1:-}" = "--pages" ]; then
  set --  # no sweep: the pages alone
  NAMES=()
else
  NAMES=("${@:-${ORDER[@]}}")
fi
for name in "${NAMES[@]}"; do
  echo "== $name: taskset -c $CORE pacro sweep ${SWEEPS[$name]} --workers 1" >&2
  # shellcheck disable=SC2086
  taskset -c "$CORE" pacro sweep ${SWEEPS[$name]} --workers 1 --no-progress
done
pacro sweep claims "$R"
# The report's figures (python benchmarks/figures.py) on the claims page.
if [ -f benchmarks/results/figures/figures.json ]; then
  {
    echo
    echo "## The report's figures, by pacro"
    echo
    echo "Made by \`python benchmarks/figures.py\` (numbers in \`../figures/figures.json\`)."
    echo
    for f in setpoint_x_error setpoint_angles paths_tip_traces torques; do
      echo "![$f](../figures/$f.png)"
      echo
    done
  } >> "$R/README.md"
fi
# The default strategy against the report's solving, cell by cell (FOLDER/comparison.md).
pairs=("exp1_mpc_fast_default exp1_mpc_baseline_default"
       "exp1_pmpc_fast_default exp1_pmpc_baseline_default"
       "exp1_mpc_fast_replicas_f4 exp1_mpc_baseline_replicas_f4"
       "exp1_pmpc_fast_replicas_f4 exp1_pmpc_baseline_replicas_f4"
       "holdout_fast holdout_baseline"
       "exp1_fast_sample160 exp1_baseline_sample160"
       "exp1_report_fast_sample160 exp1_report_baseline_sample160"
       "holdout_fast_sample144 holdout_baseline_sample144")
for pair in "${pairs[@]}"; do
  read -r a b <<<"$pair"
  if [ -d "$R/$a/records" ] && [ -d "$R/$b/records" ]; then
    pacro sweep compare "$R/$a" "$R/$b"
  fi
done
# The slices: fast against the baseline on the cells where the fast strategy fell.
for c in mpc pmpc; do
  b="$R/exp1_${c}_baseline_fast_fall_cells"
  if [ -d "$R/exp1_${c}_fast_default/records" ] && [ -d "$b/records" ]; then
    pacro sweep compare "$R/exp1_${c}_fast_default" "$b" --out "$b/comparison.md"
  fi
done
