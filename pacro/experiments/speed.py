"""Speed benchmark: pacro's solving strategy against the report's, task by task."""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import dataclass

from ..exceptions import RunFailedError
from .executors import LocalExecutor
from .grid import RunSpec
from .record import execute

SPEED_KEYS = (
    "task", "strategy", "horizon", "factor", "solve_time_median_s", "solve_time_p95_s",
    "solve_time_max_s", "iterations_mean", "deadline_misses", "solver_time_s",
    "real_time_factor", "position_error_m", "angle_error_deg", "fell",
)  # fmt: skip

TASKS = {  # benchmark task -> (run spec fields); H, f and strategy come from the case
    "pmpc-setpoint": {"controller": "pmpc", "direction": "x", "distance": 0.1, "orientation": -1},
    "mpc-setpoint": {"controller": "mpc", "direction": "x", "distance": 0.1, "orientation": -1},
    "pmpc-circle": {"controller": "pmpc", "task": "circle", "plane": "xz", "radius": 0.1,
                    "revolutions": 4},
    "pmpc-spiral": {"controller": "pmpc", "task": "spiral", "plane": "xy", "radius": 0.1,
                    "revolutions": 2, "height": 0.12},
}  # fmt: skip


@dataclass(frozen=True)
class SpeedCase:
    """One benchmark run.

    Attributes:
        task: Key of :data:`TASKS`.
        strategy: ``"fast"`` or ``"baseline"``.
        horizon: MPC nodes H.
        factor: Integration factor f.
        duration: Simulated time [s].
    """

    task: str
    strategy: str
    horizon: int
    factor: int
    duration: float = 6.0  # [s]

    def spec(self) -> RunSpec:
        """The sweep run of this case (rotated configuration, default preset)."""
        return RunSpec(strategy=self.strategy, horizon=self.horizon, factor=self.factor,
                       duration=self.duration, **TASKS[self.task])  # fmt: skip


def _row(case: SpeedCase, record: dict) -> dict:
    if record["status"] == "failed":
        raise RunFailedError(case.task, record["error"])
    row = {"task": case.task, "strategy": case.strategy, "horizon": case.horizon,
           "factor": case.factor}  # fmt: skip
    for k in (*SPEED_KEYS, "deadline_s", "solves", "preplan_time_s", "reason"):
        row.setdefault(k, record[k])
    row["host_probe_ms"] = record.get("host_probe_ms")
    return row


def speed_cases(
    horizons: Iterable[int] = (5, 10, 20),
    factors: Iterable[int] = (1, 2, 4),
    tasks: Iterable[str] = ("pmpc-setpoint", "mpc-setpoint"),
    strategies: Iterable[str] = ("fast", "baseline"),
    extra: Iterable[str] = ("pmpc-circle", "pmpc-spiral"),
    duration: float = 6.0,
) -> list[SpeedCase]:
    """The benchmark grid: tasks x H x f x strategies, plus ``extra`` tasks at H=20, f=4 fast."""
    cases = [SpeedCase(t, s, h, f, duration) for t in tasks for h in horizons for f in factors
             for s in strategies]  # fmt: skip
    cases += [SpeedCase(t, "fast", 20, 4, duration) for t in extra]
    return cases


def run_speed_benchmark(
    cases: list[SpeedCase], workers: int = 1, progress: Callable[[dict], None] | None = None
) -> list[dict]:
    """Run every case (``workers`` processes, each run pinned to one core) and add speed-ups.

    Each row gains ``speedup_vs_baseline``: the baseline's total solver time over this row's,
    for the same task, H and f (``None`` where there is no baseline row).

    Raises:
        RunFailedError: A run raised or its process died (a benchmark needs every row).
    """
    by_key = {c.spec().key: c for c in cases}
    done: dict[str, dict] = {}
    for spec, record in LocalExecutor(workers).map(execute, [c.spec() for c in cases]):
        done[spec.key] = _row(by_key[spec.key], record)
        if progress:
            progress(done[spec.key])
    rows = [done[c.spec().key] for c in cases]
    base = {(r["task"], r["horizon"], r["factor"]): r for r in rows if r["strategy"] == "baseline"}
    for r in rows:
        b = base.get((r["task"], r["horizon"], r["factor"]))
        ok = b is not None and r["solver_time_s"] and not r["fell"] and not b["fell"]
        r["speedup_vs_baseline"] = b["solver_time_s"] / r["solver_time_s"] if ok else None
        r["error_ratio_vs_baseline"] = (r["position_error_m"] / b["position_error_m"]
                                        if ok and b["position_error_m"] else None)  # fmt: skip
    return rows


def speed_markdown(rows: list[dict]) -> str:
    """The rows as a Markdown table."""
    head = (
        "| task | strategy | H | f | solve median / p95 / max [ms] | iterations | deadline "
        "misses | solver time [s] | RTF | speed-up | position error [m] | angle error [deg] "
        "| fell | host probe [ms] |"
    )
    lines = [head, "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]

    def ms(r: dict, key: str) -> str:
        v = r[key]
        return "-" if v is None else f"{1e3 * v:.2f}"

    for r in rows:
        speed = "-" if r["speedup_vs_baseline"] is None else f"{r['speedup_vs_baseline']:.1f}x"
        lines.append(
            f"| {r['task']} | {r['strategy']} | {r['horizon']} | {r['factor']} | "
            f"{ms(r, 'solve_time_median_s')} / {ms(r, 'solve_time_p95_s')} / "
            f"{ms(r, 'solve_time_max_s')} "
            f"| {r['iterations_mean']:.2f} | {r['deadline_misses']}/{r['solves']} | "
            f"{r['solver_time_s']:.3f} | {r['real_time_factor']:.2f} | {speed} | "
            f"{r['position_error_m']:.3e} | {r['angle_error_deg']:.3e} | {r['fell']} | "
            f"{'-' if r.get('host_probe_ms') is None else format(r['host_probe_ms'], '.3f')} |"
        )
    return "\n".join(lines)
