"""The run folder ``<out>/<run-id>/``: what a run has finished, kept on disk as it finishes.

* ``run.json``: the manifest (run id, configuration hash, gnbverify version, the options that
  decide which cases run and with which numbers, the sessions that worked on it);
* ``cases.jsonl``: one JSON line per finished case, appended (and flushed to disk) as the case
  finishes, with the configuration hash, the case id, its seed and the gnbverify version;
* ``series/<requirement>.json``: the time series of the worst case so far of each requirement
  (replaced atomically when a worse case finishes), for the report's plots;
* ``timeseries/<scenario>-<index>/``: each case the run keeps (``--keep-timeseries
  failing|worst|all``), as ``gnbverify simulate`` writes it without the plots: the whole log
  (``timeseries.parquet``, ``.csv`` without pyarrow), events, per-mode extremes, schedule and
  ``case.json`` (:func:`gnbverify.simulation.output.load_case` reads it back).

The report files are written next to them at the end (:mod:`gnbverify.reports.writer`). A run
that stops for any reason (Ctrl-C, a killed process, a full disk) keeps every finished case, and
``gnbverify run ... --resume RUN_DIR`` runs only the cases that are not in ``cases.jsonl``.
"""

from __future__ import annotations

import hashlib
import json
import math
import os
import re
import shutil
import sys
from collections.abc import Iterable, Iterator, Mapping
from pathlib import Path

import numpy as np

from ..reports.files import AppendLog, OutputError, atomic_write_text
from .plan import CaseSpec
from .runner import CaseOutcome

MANIFEST, CASES, SERIES, TIMESERIES = "run.json", "cases.jsonl", "series", "timeseries"
KEEP_MODES = ("failing", "worst", "all")
"""``--keep-timeseries``: the cases whose whole log is kept: those failing a requirement, the worst
case of each requirement, or every case."""
FORMAT = 1
"""Version of the run folder's layout."""


def config_hash(files: Iterable[str | Path], settings: Mapping[str, object]) -> str:
    """SHA-256 over the contents of the configuration files and the settings that decide the
    cases and their numbers (profile, seed, selection); not over options that do not (workers,
    backend, shard: shards of one run share the hash)."""
    h = hashlib.sha256()
    for digest in sorted(hashlib.sha256(Path(f).read_bytes()).hexdigest() for f in files):
        h.update(digest.encode())
    h.update(json.dumps(settings, sort_keys=True, default=str).encode())
    return h.hexdigest()


def _plain(x):
    """JSON-ready copy of a value (numpy arrays and tuples as lists; NaN and infinities kept)."""
    if isinstance(x, dict):
        return {str(k): _plain(v) for k, v in x.items()}
    if isinstance(x, (list, tuple, np.ndarray)):
        return [_plain(v) for v in x]
    if isinstance(x, np.floating):
        return float(x)
    if isinstance(x, np.integer):
        return int(x)
    if isinstance(x, np.bool_):
        return bool(x)
    return x


def _tuples(x):
    return tuple([_tuples(v) for v in x]) if type(x) is list else x  # json.loads makes exact lists


def dumps(obj) -> str:
    """One line of JSON; floats as their shortest exact repr (they read back bit for bit)."""
    return json.dumps(_plain(obj), separators=(",", ":"), allow_nan=True)


def outcome_record(outcome: CaseOutcome, chash: str, version: str) -> dict:
    """The line of ``cases.jsonl`` for a finished case."""
    s = outcome.spec
    return {"config_hash": chash, "gnbverify_version": version, "case": s.case_id, "seed": str(s.seed),
            "scenario": s.scenario_id, "index": s.index, "grid_point": s.grid_point, "mc_index": s.mc_index,
            "scenario_seed": s.scenario_seed, "grid_values": s.grid_values, "drawn": s.drawn,
            "variant": s.variant, "overrides": s.overrides,
            "status": "error" if outcome.error is not None else "ok", "error": outcome.error,
            "metrics": outcome.metrics, "companions": outcome.companions, "errors": outcome.errors, "built": outcome.built, "tries": outcome.tries,
            "wall_time_s": outcome.wall_time_s, "simulated_s": outcome.sim_duration_s}


def record_outcome(rec: Mapping) -> CaseOutcome:
    """The :class:`CaseOutcome` a ``cases.jsonl`` line describes (without its time series)."""
    spec = CaseSpec(rec["scenario"], rec["index"], rec["grid_point"], rec["mc_index"], int(rec["seed"]),
                    rec["scenario_seed"], dict(rec["grid_values"]), {k: _tuples(v) for k, v in rec["drawn"].items()},
                    rec.get("variant", ""), {k: _tuples(v) for k, v in rec.get("overrides", {}).items()})
    return CaseOutcome(spec, metrics=dict(rec["metrics"]), companions=dict(rec.get("companions", {})),
                       errors=dict(rec["errors"]), error=rec["error"],
                       built={k: _tuples(v) for k, v in rec["built"].items()}, wall_time_s=rec["wall_time_s"],
                       sim_duration_s=rec["simulated_s"], tries=rec["tries"])


class RunFolder:
    """A run folder on disk (see the module docstring)."""

    def __init__(self, path: str | Path) -> None:
        self.path = Path(path)

    @property
    def cases_file(self) -> Path:
        return self.path / CASES

    # ---------------------------------------------------------------- manifest

    @classmethod
    def create(cls, path: str | Path, manifest: dict) -> RunFolder:
        """Make the folder and write its manifest: this is the check that ``--out`` is writable,
        done before any case runs (raises :class:`OutputError`)."""
        folder = cls(path)
        try:
            folder.path.mkdir(parents=True, exist_ok=False)
            (folder.path / SERIES).mkdir()
        except OSError as exc:
            raise OutputError(f"cannot write to the report folder {folder.path.parent}: {exc.strerror or exc}") from exc
        try:
            folder.write_manifest({"format": FORMAT, **manifest})
            AppendLog(folder.cases_file).close()
        except OutputError:
            shutil.rmtree(folder.path, ignore_errors=True)  # nothing ran: leave nothing behind
            raise
        return folder

    def manifest(self) -> dict:
        file = self.path / MANIFEST
        try:
            return json.loads(file.read_text(encoding="utf-8"))
        except FileNotFoundError:
            raise OutputError(f"{self.path} is not a gnbverify run folder (no {MANIFEST})") from None
        except json.JSONDecodeError as exc:
            raise OutputError(f"{file} is not valid JSON: {exc}") from None

    def write_manifest(self, manifest: dict) -> None:
        atomic_write_text(self.path / MANIFEST, json.dumps(_plain(manifest), indent=1, allow_nan=True))

    # ---------------------------------------------------------------- finished cases

    def records(self) -> Iterator[dict]:
        """Every finished case's record, in the order they finished (a case listed twice: the first).

        A last line without its newline (the process was killed while writing it) is skipped
        with a warning: that case is simply not finished.
        """
        seen: set[str] = set()
        try:
            f = open(self.cases_file, "rb")
        except FileNotFoundError:
            return
        with f:
            for n, raw in enumerate(f, 1):
                if not raw.endswith(b"\n"):
                    print(f"gnbverify: warning: {self.cases_file}:{n}: incomplete last line ignored", file=sys.stderr)
                    break
                rec = json.loads(raw)
                if rec["case"] not in seen:
                    seen.add(rec["case"])
                    yield rec

    def finished(self) -> set[str]:
        """Ids of the finished cases."""
        return {r["case"] for r in self.records()}

    def appender(self) -> AppendLog:
        """The case file opened for appending, a last line cut off mid-write (a killed process)
        removed first so the next record starts on a line of its own."""
        try:
            with open(self.cases_file, "rb+") as f:
                data = f.read()
                if data and not data.endswith(b"\n"):
                    f.truncate(data.rfind(b"\n") + 1)
        except FileNotFoundError:
            pass
        except OSError as exc:
            raise OutputError(f"could not repair {self.cases_file}: {exc.strerror or exc}") from exc
        return AppendLog(self.cases_file)

    # ---------------------------------------------------------------- worst series

    def write_series(self, requirement_id: str, key: tuple[float, int], case_id: str,
                     series: tuple[np.ndarray, np.ndarray, str, dict]) -> None:
        t, y, label, shade = series
        atomic_write_text(self.path / SERIES / f"{requirement_id}.json",
                          dumps({"key": list(key), "case": case_id, "t": t, "y": y, "label": label, "shade": shade}))

    def series(self) -> dict[str, dict]:
        """Per requirement: ``{"key", "case", "t", "y", "label", "shade"}`` of the worst case so far."""
        out = {}
        for file in sorted((self.path / SERIES).glob("*.json")):
            rec = json.loads(file.read_text(encoding="utf-8"))
            rec["key"] = tuple(rec["key"])
            rec.setdefault("shade", {"modes": {}, "windows": {}})
            out[file.stem] = rec
        return out

    # ---------------------------------------------------------------- kept time series

    def keep_case(self, spec: CaseSpec, result, profile: str, source_file: str | Path) -> Path:
        """Keep a simulated case (:func:`~gnbverify.simulation.output.write_tables`, the log as
        Parquet with pyarrow, else CSV) in ``timeseries/<scenario>-<index>/``, all or nothing
        (written beside it, then renamed into place)."""
        from ..simulation.output import write_tables

        final = self.path / TIMESERIES / timeseries_stem(spec.case_id)
        tmp = final.with_name(f".{final.name}.tmp-{os.getpid()}")
        try:
            shutil.rmtree(tmp, ignore_errors=True)
            write_tables(result, tmp, spec=spec, profile=profile, source_file=source_file, formats=("parquet",))
            shutil.rmtree(final, ignore_errors=True)
            os.replace(tmp, final)
        except OSError as exc:
            shutil.rmtree(tmp, ignore_errors=True)
            raise OutputError(f"could not write {final}: {exc.strerror or exc}") from exc
        return final

    def kept_cases(self) -> list[Path]:
        """The folder of every kept case."""
        folder = self.path / TIMESERIES
        if not folder.is_dir():
            return []
        return [f for f in sorted(folder.iterdir()) if f.is_dir() and not f.name.startswith(".")]

    def timeseries_file(self, case_id: str) -> Path | None:
        """The kept time-series table of a case, if the run kept it."""
        from ..simulation.output import timeseries_table

        folder = self.path / TIMESERIES / timeseries_stem(case_id)
        return timeseries_table(folder) if (folder / "case.json").is_file() else None

    def prune_timeseries(self, keep: set[str]) -> None:
        """Remove the kept cases not in ``keep`` (``--keep-timeseries worst``: a case that was the
        worst so far and no longer is)."""
        stems = {timeseries_stem(c) for c in keep}
        for f in self.kept_cases():
            if f.name not in stems:
                shutil.rmtree(f, ignore_errors=True)


def timeseries_stem(case_id: str) -> str:
    """The file stem of a case's kept time series: ``<scenario>-<index>``, characters other than
    letters, digits, ``_`` and ``.`` in the scenario id written as ``_``."""
    sid, _, idx = case_id.rpartition("/")
    return f"{re.sub(r'[^A-Za-z0-9_.]', '_', sid)}-{idx}"


def worse(key: tuple[float, int], than: tuple[float, int] | None) -> bool:
    """Whether a series key (-margin, -ordinal) is worse than another: larger shortfall, ties to
    the lower case ordinal (the case :func:`~gnbverify.execution.harness.judge` names the worst)."""
    if than is None:
        return True
    a, b = key[0], than[0]
    if math.isnan(a) or math.isnan(b):
        return math.isnan(a) and (not math.isnan(b) or key[1] > than[1])
    return key > than


__all__ = ["KEEP_MODES", "OutputError", "RunFolder", "config_hash", "dumps", "outcome_record", "record_outcome",
           "timeseries_stem", "worse"]
