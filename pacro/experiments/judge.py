"""The judge: a pre-registered set of runs and a paired verdict against a committed reference.

The set (``judge_set.json`` beside this module, made once by ``python
benchmarks/judge_set.py``) lists each slice's runs and why they are in it; the thresholds
(``judge_thresholds.json``) say, with their reasons, what counts as a regression. A judge
folder holds the candidate's records (a sweep folder: resumable, one code version) and
``judge.json`` (which set, which digest, which strategy). :func:`judge` pairs the candidate's
runs with the reference's, run by run, and gives per slice: falls and crashes with an exact
McNemar test on the discordant pairs, the paired median ratio of the tip error and of the
torque rate with bootstrap 95 % intervals, and the solve-time ratio beside the host probes'
ratio (information: timing verdicts come from the interleaved protocol,
``benchmarks/speed_interleaved.py``, not from runs made hours apart).
"""

from __future__ import annotations

import hashlib
import json
import math
from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np
import pandas as pd

from .._io import write_atomic
from .._registry import lookup
from ..exceptions import InputError, ParameterError
from .grid import RunSpec
from .rates import mcnemar_p, median_ratio
from .store import ResultStore

SET_FILE = Path(__file__).parent / "judge_set.json"
THRESHOLDS_FILE = Path(__file__).parent / "judge_thresholds.json"
META = "judge.json"


class JudgeInputError(InputError):
    """A judge folder or reference that cannot be judged (another set, mixed code versions)."""

    def __init__(self, path: str, problem: str) -> None:
        self.path, self.problem = path, problem
        super().__init__(f"{path}: {problem}")


@dataclass(frozen=True)
class JudgeSet:
    """The pre-registered runs, by slice.

    Attributes:
        slices: Slice name -> its runs (strategy ``fast``; :meth:`specs` sets the judged one).
        why: Slice name -> why it is in the set.
        digest: SHA-256 (16 hex digits) of the runs: a reference of another set differs.
    """

    slices: dict[str, tuple[RunSpec, ...]]
    why: dict[str, str]
    digest: str

    @classmethod
    def of(cls, slices: dict[str, Sequence[RunSpec]], why: dict[str, str] | None = None
           ) -> JudgeSet:  # fmt: skip
        """A set of these slices (its digest computed from the runs' keys)."""
        slices = {name: tuple(specs) for name, specs in slices.items()}
        keys = json.dumps({n: [s.key for s in v] for n, v in slices.items()}, sort_keys=True)
        return cls(slices, why or dict.fromkeys(slices, ""),
                   hashlib.sha256(keys.encode()).hexdigest()[:16])  # fmt: skip

    def specs(self, slices: Sequence[str] | None = None, strategy: str = "fast"
              ) -> list[RunSpec]:  # fmt: skip
        """The runs of ``slices`` (default: all), with ``strategy``, each once."""
        names = list(self.slices) if not slices else list(slices)
        for name in names:
            lookup(self.slices, "judge slice", name)
        runs = (replace(s, strategy=strategy) for name in names for s in self.slices[name])
        return list({s.key: s for s in runs}.values())


def load_judge_set(path: str | Path = SET_FILE) -> JudgeSet:
    """Read a judge set file (``judge_set.json``).

    Raises:
        JudgeInputError: Missing or malformed, or a run that is not a valid spec.
    """
    path = Path(path)
    try:
        doc = json.loads(path.read_text())
        slices = {name: tuple(RunSpec(**{k: (tuple(tuple(p) for p in v) if k == "settings"
                                             else v)
                                         for k, v in run.items() if k != "why"})
                              for run in s["runs"])
                  for name, s in doc["slices"].items()}  # fmt: skip
        why = {name: s["why"] for name, s in doc["slices"].items()}
    except (OSError, ValueError, KeyError, TypeError) as e:
        raise JudgeInputError(str(path), f"not a judge set ({e})") from e
    return JudgeSet.of(slices, why)


@dataclass(frozen=True)
class Thresholds:
    """What counts as a regression (pre-registered, ``judge_thresholds.json``).

    Attributes:
        net_failures: More failed runs (falls, crashes, errors) than the reference in a
            slice, net of the ones it no longer fails, at least this many ...
        net_failure_share: ... and at least this share of the slice's runs [-]; or
        mcnemar_p: the exact McNemar test on the discordant pairs below this (one-sided).
        error_ratio: The bootstrap interval of the paired median tip-error ratio lies wholly
            above this [-].
        smoothness_ratio: The interval of the paired median torque-rate ratio lies wholly
            above this [-].
        min_pairs: Ratios are judged on at least this many runs balanced in both.
        bootstrap: Resamples of the intervals.
        seed: Seed of the resampling.
        why: The reasoning, by threshold.
    """

    net_failures: int = 2
    net_failure_share: float = 0.05  # [-]
    mcnemar_p: float = 0.05
    error_ratio: float = 1.10  # [-]
    smoothness_ratio: float = 1.25  # [-]
    min_pairs: int = 5
    bootstrap: int = 2000
    seed: int = 0
    why: dict = field(default_factory=dict)

    def __post_init__(self) -> None:
        if not (isinstance(self.net_failures, int) and self.net_failures >= 1):
            raise ParameterError("net_failures", self.net_failures, "an integer >= 1")
        for name in ("error_ratio", "smoothness_ratio"):
            if not getattr(self, name) >= 1.0:
                raise ParameterError(name, getattr(self, name), "a number >= 1")


def load_thresholds(path: str | Path = THRESHOLDS_FILE) -> Thresholds:
    """Read the thresholds file (values and their reasons)."""
    try:
        doc = json.loads(Path(path).read_text())
        return Thresholds(**{k: v["value"] for k, v in doc.items()},
                          why={k: v["why"] for k, v in doc.items()})  # fmt: skip
    except (OSError, ValueError, KeyError, TypeError) as e:
        raise JudgeInputError(str(path), f"not a thresholds file ({e})") from e


# -- the judge folder ----------------------------------------------------------------------------


def prepare_folder(folder: str | Path, judge_set: JudgeSet, strategy: str,
                   slices: Sequence[str] | None = None) -> ResultStore:  # fmt: skip
    """Check (or start) a judge folder for this set and strategy; its store.

    Raises:
        JudgeInputError: The folder holds a judge of another set or strategy.
    """
    store = ResultStore(folder)
    meta_path = Path(folder) / META
    if meta_path.is_file():
        meta = json.loads(meta_path.read_text())
        if meta.get("set") != judge_set.digest or meta.get("strategy") != strategy:
            raise JudgeInputError(str(folder), f"holds the judge of set {meta.get('set')} "
                                  f"({meta.get('strategy')}); this is set "
                                  f"{judge_set.digest} ({strategy}): use a new folder")
    store.check_writable()
    write_atomic(meta_path, json.dumps({"set": judge_set.digest, "strategy": strategy,
                                        "slices": list(slices or judge_set.slices)},
                                       indent=1) + "\n")  # fmt: skip
    return store


def read_judge(folder: str | Path, judge_set: JudgeSet) -> tuple[dict, pd.DataFrame]:
    """A judge folder's metadata and records, checked against the set.

    Raises:
        JudgeInputError: Not a judge folder, another set, or records of several code versions.
    """
    meta_path = Path(folder) / META
    if not meta_path.is_file():
        raise JudgeInputError(str(folder), f"no {META}: not a judge folder (pacro judge --out)")
    meta = json.loads(meta_path.read_text())
    if meta.get("set") != judge_set.digest:
        raise JudgeInputError(str(folder), f"is the judge of set {meta.get('set')}, not of "
                                           f"this set {judge_set.digest}")  # fmt: skip
    frame = ResultStore(folder).load()
    versions = frame["provenance.fingerprint"].fillna("unknown").unique() \
        if "provenance.fingerprint" in frame else ["unknown"]  # fmt: skip
    if len(versions) > 1:
        raise JudgeInputError(str(folder), "holds records of several code versions ("
                              + ", ".join(map(str, versions)) + "): judge one version")
    return meta, frame


# -- statistics ----------------------------------------------------------------------------------


def _failed(frame: pd.DataFrame) -> pd.Series:
    outcome = frame["outcome"] if "outcome" in frame else pd.Series("", index=frame.index)
    return frame["status"].isin(["fell", "failed"]) | outcome.isin(["fell", "crashed"])


def _torque_rate(frame: pd.DataFrame) -> pd.Series:
    cols = [c for c in frame.columns if c.startswith("torque_rate_nm.")]
    return frame[cols].astype(float).mean(axis=1) if cols else pd.Series(np.nan, frame.index)


# -- the verdict ---------------------------------------------------------------------------------


@dataclass(frozen=True)
class SliceVerdict:
    """One slice, candidate against reference, paired run by run.

    Attributes:
        name: The slice.
        runs: Runs of the slice.
        paired: Runs present in both.
        identical: Paired runs with the same outcome, tip error and tilt to the last digit.
        failures: Failed runs (fell, crashed, error) of the reference and of the candidate.
        discordant: (the candidate fails, the reference balances), (the reverse).
        mcnemar_p: One-sided exact McNemar p that the candidate fails more.
        error_ratio: Median candidate / reference tip error over runs balanced in both,
            with its 95 % interval [-].
        smoothness_ratio: The same for the mean torque rate [-].
        solve_time_ratio: Median ratio of the median solve times [-] (information).
        probe_ratio: Median ratio of the host probes [-] (how much faster the host was).
        regressions: Which thresholds the candidate broke.
        improvements: Where it is better by the same rules.
    """

    name: str
    runs: int
    paired: int
    identical: int
    failures: tuple[int, int]
    discordant: tuple[int, int]
    mcnemar_p: float
    error_ratio: tuple[float, float, float]
    smoothness_ratio: tuple[float, float, float]
    solve_time_ratio: float
    probe_ratio: float
    regressions: tuple[str, ...]
    improvements: tuple[str, ...]


@dataclass(frozen=True)
class JudgeVerdict:
    """The judge's answer.

    Attributes:
        slices: Per slice.
        verdict: ``same`` (every paired run identical), ``no regression`` or ``regression``.
        reference: The reference's code fingerprint.
        candidate: The candidate's.
        missing: Runs of the judged slices the candidate has no record of.
    """

    slices: tuple[SliceVerdict, ...]
    verdict: str
    reference: str
    candidate: str
    missing: int

    @property
    def regression(self) -> bool:
        """The candidate broke a threshold somewhere."""
        return self.verdict == "regression"

    def line(self) -> str:
        """The one verdict line."""
        runs = sum(s.paired for s in self.slices)
        same = sum(s.identical for s in self.slices)
        head = f"judge: {self.verdict} ({same} of {runs} paired runs identical"
        if self.missing:
            head += f", {self.missing} without a record"
        head += f"; candidate {self.candidate} against reference {self.reference})"
        broken = [f"{s.name}: {', '.join(s.regressions)}" for s in self.slices if s.regressions]
        return head + ("" if not broken else ": " + "; ".join(broken))


def _slice_verdict(name: str, runs: int, ref: pd.DataFrame, new: pd.DataFrame,
                   t: Thresholds) -> SliceVerdict:  # fmt: skip
    both = ref.index.intersection(new.index)
    fr, fn = _failed(ref).reindex(both), _failed(new).reindex(both)
    worse, better = int((fn & ~fr).sum()), int((fr & ~fn).sum())
    p = mcnemar_p(worse, better)
    ok = ~fr & ~fn
    err = median_ratio(new.loc[ok[ok].index, "position_error_m"],
                       ref.loc[ok[ok].index, "position_error_m"], t.bootstrap, t.seed)
    smooth = median_ratio(_torque_rate(new).loc[ok[ok].index],
                          _torque_rate(ref).loc[ok[ok].index], t.bootstrap, t.seed)
    same_cols = ["status", "position_error_m", "angle_error_deg"]
    identical = int(sum(all(_same(ref.at[k, c], new.at[k, c]) for c in same_cols if c in ref)
                        for k in both))  # fmt: skip

    def ratio(col: str) -> float:
        if col not in ref or col not in new:
            return math.nan
        r = new.loc[both, col].astype(float) / ref.loc[both, col].astype(float)
        r = r[np.isfinite(r)]
        return float(r.median()) if len(r) else math.nan

    regressions, improvements = [], []
    need = max(t.net_failures, math.ceil(t.net_failure_share * max(runs, 1)))
    if worse - better >= need or (worse > better and p < t.mcnemar_p):
        regressions.append(f"{worse - better} more failed runs ({worse} vs {better} "
                           f"discordant, McNemar p {p:.3g})")
    if better - worse >= need or (better > worse and mcnemar_p(better, worse) < t.mcnemar_p):
        improvements.append(f"{better - worse} fewer failed runs")
    n_ok = int(ok.sum())
    if n_ok >= t.min_pairs:
        if err[1] > t.error_ratio:
            regressions.append(f"tip error x{err[0]:.3g} [{err[1]:.3g}, {err[2]:.3g}]")
        if err[2] < 1.0 / t.error_ratio:
            improvements.append(f"tip error x{err[0]:.3g}")
        if smooth[1] > t.smoothness_ratio:
            regressions.append(f"torque rate x{smooth[0]:.3g} [{smooth[1]:.3g}, "
                               f"{smooth[2]:.3g}]")
    return SliceVerdict(name, runs, len(both), identical, (int(fr.sum()), int(fn.sum())),
                        (worse, better), p, err, smooth, ratio("solve_time_median_s"),
                        ratio("host_probe_ms"), tuple(regressions),
                        tuple(improvements))  # fmt: skip


def _same(a, b) -> bool:
    if isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b):
        return True
    return a == b


def judge(reference: str | Path, candidate: str | Path, judge_set: JudgeSet,
          thresholds: Thresholds, slices: Sequence[str] | None = None) -> JudgeVerdict:
    """Compare a candidate judge folder with a reference one, run by run.

    Raises:
        JudgeInputError: Either is not a judge of this set, holds several code versions, or
            the two were made with different strategies.
    """
    ref_meta, ref = read_judge(reference, judge_set)
    new_meta, new = read_judge(candidate, judge_set)
    if ref_meta["strategy"] != new_meta["strategy"]:
        raise JudgeInputError(str(reference), f"was made with the {ref_meta['strategy']} "
                              f"strategy, the candidate with {new_meta['strategy']}")
    strategy = new_meta["strategy"]
    names = list(slices) if slices else list(judge_set.slices)
    for name in names:
        lookup(judge_set.slices, "judge slice", name)
    ref, new = ref.set_index("key"), new.set_index("key")
    out, missing = [], 0
    for name in names:
        keys = list(dict.fromkeys(replace(s, strategy=strategy).key
                                  for s in judge_set.slices[name]))  # fmt: skip
        missing += sum(k not in new.index for k in keys)
        r = ref.loc[ref.index.intersection(keys)]
        c = new.loc[new.index.intersection(keys)]
        out.append(_slice_verdict(name, len(keys), r, c, thresholds))
    verdict = "regression" if any(s.regressions for s in out) else (
        "same" if all(s.identical == s.paired == s.runs for s in out) else "no regression")
    fp = lambda f: str(f["provenance.fingerprint"].iloc[0]) if len(f) else "-"  # noqa: E731
    return JudgeVerdict(tuple(out), verdict, fp(ref), fp(new), missing)


def verdict_markdown(v: JudgeVerdict, command: str) -> str:
    """The verdict as a Markdown page (one row per slice)."""
    def iv(r: tuple[float, float, float]) -> str:
        return "-" if math.isnan(r[0]) else f"{r[0]:.3g} [{r[1]:.3g}, {r[2]:.3g}]"

    lines = [f"<!-- produced by `{command}` -->", "", f"**{v.line()}**", "",
             "| slice | runs | paired | identical | failed (ref / new) | discordant (new / ref "
             "fails alone) | McNemar p | tip error ratio [95 %] | torque rate ratio [95 %] | "
             "solve time ratio | host probe ratio | regressions |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]  # fmt: skip
    for s in v.slices:
        lines.append(f"| {s.name} | {s.runs} | {s.paired} | {s.identical} | "
                     f"{s.failures[0]} / {s.failures[1]} | {s.discordant[0]} / "
                     f"{s.discordant[1]} | {s.mcnemar_p:.3g} | {iv(s.error_ratio)} | "
                     f"{iv(s.smoothness_ratio)} | {s.solve_time_ratio:.3g} | "
                     f"{s.probe_ratio:.3g} | {'; '.join(s.regressions) or '-'} |")
    lines += ["", "Solve-time ratios are information only: the reference and the candidate "
              "ran at different times (the host probe ratio says how differently fast the "
              "host was); a timing claim is measured interleaved "
              "(`python benchmarks/speed_interleaved.py`)."]
    return "\n".join(lines) + "\n"
