"""MkDocs hook: publish benchmarks/README.md (the benchmark index) and the results' figures.

The figures stay where the benchmark commands write them (``benchmarks/results/``); the site
gets copies under ``figures/``, so the pages show what the commands measured, never a copy
that could fall behind.
"""

from pathlib import Path

from mkdocs.structure.files import File

ROOT = Path(__file__).resolve().parent.parent
RESULTS = ROOT / "benchmarks" / "results"

FIGURES = {  # site path -> file under benchmarks/results/
    "figures/headline_x_error.png": "figures/setpoint_x_error.png",
    "figures/headline_angles.png": "figures/setpoint_angles.png",
    "figures/paths_tip_traces.png": "figures/paths_tip_traces.png",
    "figures/torques.png": "figures/torques.png",
    "figures/exp1_pmpc_fast.png": "experiments/exp1_pmpc_fast_default/figures/"
                                  "setpoint_pmpc_fast_default_beta1.png",
    "figures/exp1_mpc_fast.png": "experiments/exp1_mpc_fast_default/figures/"
                                 "setpoint_mpc_fast_default_beta1.png",
    "figures/rig_setpoints_pmpc.png": "rig/figures/"
                                      "setpoint_pmpc_fast_default_beta1_noise0.0005.png",
    "figures/rig_paths_pmpc.png": "rig/figures/paths_pmpc_fast_default_beta1_noise0.0005.png",
    "figures/real_hold_tip.png": "real/hold_tip.png",
    "figures/real_tracking_tip.png": "real/tracking_tip.png",
    "figures/real_tracking_torques.png": "real/tracking_torques.png",
}


def on_files(files, config):
    """Add ``benchmarks.md`` from ``benchmarks/README.md`` and the figures the pages show."""
    text = (ROOT / "benchmarks" / "README.md").read_text()
    files.append(File.generated(config, "benchmarks.md", content=text))
    for site, source in FIGURES.items():
        files.append(File.generated(config, site, content=(RESULTS / source).read_bytes()))
    return files
