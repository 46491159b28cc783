"""Every run says what code and machine made it; a sweep folder holds one code version."""

import json
import shutil
from pathlib import Path

import pytest
from click.testing import CliRunner

from pacro import _provenance
from pacro.cli import main
from pacro.control import RunConfig, SetpointTask, run
from pacro.exceptions import MixedVersionError
from pacro.experiments import ResultStore, RunSpec, plan_sweep, write_report


def test_provenance_names_code_libraries_and_cpu():
    p = _provenance.provenance()
    assert len(p["fingerprint"]) == 16
    assert set(p["versions"]) == {"pin", "crocoddyl", "mujoco", "numpy"}
    assert all(p["versions"].values()) and p["cpu"]
    if (Path(_provenance.LIBRARY).parent / ".git").exists():
        assert len(p["git_commit"]) == 40 and isinstance(p["git_dirty"], bool)


def test_fingerprint_follows_the_library_source_only(tmp_path):
    root = tmp_path / "pacro"
    shutil.copytree(_provenance.LIBRARY, root, ignore=shutil.ignore_patterns("__pycache__"))
    before = _provenance.fingerprint(root)
    assert before == _provenance.fingerprint(_provenance.LIBRARY)
    (root / "NOTES.md").write_text("docs do not count")
    assert _provenance.fingerprint(root) == before
    module = root / "control" / "mpc.py"
    module.write_text(module.read_text() + "\n# any change to what runs counts\n")
    assert _provenance.fingerprint(root) != before


def test_summaries_and_saved_runs_carry_provenance_and_the_host_probe(tmp_path):
    result = run(SetpointTask(), RunConfig(controller="mpc", duration=0.05))
    assert result.summary()["provenance"] == _provenance.provenance()
    out = tmp_path / "run"
    cli = CliRunner().invoke(main, ["run-setpoint", "--controller", "mpc", "--duration", "0.05",
                                    "--no-plots", "--out", str(out)])
    assert cli.exit_code == 0, cli.output
    summary = json.loads((out / "summary.json").read_text())
    assert summary["provenance"]["fingerprint"] == _provenance.provenance()["fingerprint"]
    assert 0 < summary["host_probe_ms"] < 1e3


def _store_with(tmp_path, fingerprint: str) -> tuple[ResultStore, list[RunSpec]]:
    specs = [RunSpec(controller="mpc", direction=d, distance=0.1, orientation=-1, duration=0.05)
             for d in ("x", "y")]  # fmt: skip
    store = ResultStore(tmp_path)
    store.check_writable()
    record = {**specs[0].grid_keys(), "key": specs[0].key, "label": specs[0].label,
              "status": "ok", "error": "", "fell": False, "position_error_m": 1e-3,
              "angle_error_deg": 0.1, "solver_time_s": 0.1, "deadline_misses": 0,
              "wall_time_s": 1.0, "provenance.fingerprint": fingerprint,
              "provenance.git_commit": "0" * 40}  # fmt: skip
    store.write(record)
    return store, specs


def test_a_sweep_refuses_to_mix_code_versions_unless_asked(tmp_path):
    store, specs = _store_with(tmp_path, "0123456789abcdef")
    with pytest.raises(MixedVersionError, match="0123456789abcdef"):
        plan_sweep(specs, store)
    assert len(plan_sweep(specs, store, allow_mixed=True).pending) == 1
    # a folder already complete is not refused: nothing would be added
    assert plan_sweep(specs[:1], store).pending == ()
    same, _ = _store_with(tmp_path / "same", _provenance.provenance()["fingerprint"])
    assert len(plan_sweep(specs, same).pending) == 1


def test_the_cli_refuses_in_one_line_and_the_report_names_the_versions(tmp_path):
    store, _ = _store_with(tmp_path, "0123456789abcdef")
    args = ["sweep", "setpoints", "--controller", "mpc", "--config", "rotated", "--task",
            "y,0.1,-1", "--horizon", "20", "--factor", "4", "--duration", "0.05", "--out",
            str(tmp_path), "--no-progress"]  # fmt: skip
    refused = CliRunner().invoke(main, args)
    assert refused.exit_code == 2 and "--allow-mixed" in refused.output
    assert refused.output.count("\n") == 1
    second = json.loads(next(store.records_dir.glob("*.json")).read_text())
    second.update(key="0" * 16, direction="z",
                  **{"provenance.fingerprint": _provenance.provenance()["fingerprint"]})
    (store.records_dir / f"{second['key']}.json").write_text(json.dumps(second))
    write_report(store)
    text = (tmp_path / "report.md").read_text()
    assert "Mixed code versions" in text and "0123456789abcdef" in text
