"""Files of one simulated case: the time-series table (CSV, and Parquet when pyarrow is installed),
the mode transitions, the per-mode running extremes and the target schedule (with a planned
schedule's imaging windows) (the checks read
both), the case's provenance (``case.json``) and PNG plots matching the paper's figures, each
shaded by flight-software mode; :func:`load_case` reads a written case back, so every check
evaluates on it as on the simulated case."""

from __future__ import annotations

import json
from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np
import pandas as pd

from .modes import MODES
from .result import SimResult

# (file name, title, column prefix, y label) - the paper's figures plus wheel momentum
_VECTOR_PLOTS = (
    ("angular_velocity.png", "Angular velocity (true; dashed: estimated)", "omega_true_{}_deg_s", "deg/s"),
    ("dipole.png", "Magnetorquer dipole", "dipole_{}_Am2", "A m$^2$"),
    ("control_torque.png", "Commanded control torque L", "control_torque_{}_Nm", "N m"),
)

MODE_COLOURS = dict(zip(MODES, ("#9467bd", "#ff7f0e", "#2ca02c", "#1f77b4", "#d62728")))
"""The colour each flight-software mode is shaded in, in every plot (simulate's and the report's)."""


def mode_intervals(t: np.ndarray, modes: Sequence[str]) -> dict[str, list[tuple[float, float]]]:
    """Mode name -> the time intervals ``(t0, t1)`` spent in it (each sample stands for half a
    log step either side), for the modes that occur."""
    t = np.asarray(t, float)
    modes = np.asarray(modes, dtype=object)
    if t.size == 0:
        return {}
    half = 0.5 * float(np.median(np.diff(t))) if t.size > 1 else 0.0
    out: dict[str, list[tuple[float, float]]] = {}
    change = np.flatnonzero(modes[1:] != modes[:-1]) + 1
    starts, ends = np.concatenate([[0], change]), np.concatenate([change - 1, [t.size - 1]])
    for i0, i1 in zip(starts, ends):
        out.setdefault(str(modes[i0]), []).append((max(t[i0] - half, t[0]), min(t[i1] + half, t[-1])))
    return out


def shade(ax, modes: Mapping[str, Sequence], windows: Mapping[str, Sequence] | None = None, *,
          scale: float = 1.0) -> None:
    """Shade ``modes`` (name -> intervals [s], full height, each mode in its colour) and
    ``windows`` (name -> intervals, a hatched band along the bottom) on ``ax``, whose x axis is
    time divided by ``scale``; each gets a legend entry. One collection per name (``broken_barh``)."""
    where = ax.get_xaxis_transform()  # x in data, y in axes fractions
    for name, spans in modes.items():
        bars = [(t0 / scale, (t1 - t0) / scale) for t0, t1 in spans]
        if bars:
            ax.broken_barh(bars, (0.0, 1.0), transform=where, facecolors=MODE_COLOURS.get(name, "0.5"), alpha=0.12,
                           lw=0, label=name, zorder=0)
    for j, (name, spans) in enumerate((windows or {}).items()):
        bars = [(t0 / scale, (t1 - t0) / scale) for t0, t1 in spans]
        if bars:
            ax.broken_barh(bars, (0.06 * j, 0.05), transform=where, facecolors="none", edgecolors="0.25",
                           hatch="////", lw=0.0, label=name, zorder=1)


def _time_axis(ts):
    t = ts["t_s"]
    return (t / 3600.0, "time [h]", 3600.0) if t.iloc[-1] > 3 * 3600 else (t / 60.0, "time [min]", 60.0)


def _pyplot():
    """pyplot on the Agg backend, imported when a figure is drawn: the tables, and the report
    reading a kept case back, need no matplotlib."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def plot_case(result: SimResult, out_dir: Path) -> list[Path]:
    """Write the PNG figures of one case into ``out_dir`` (shaded by mode); returns their paths."""
    plt = _pyplot()
    ts = result.timeseries
    t, tlabel, scale = _time_axis(ts)
    spans = mode_intervals(ts["t_s"].to_numpy(float), ts["mode"].astype(str).to_numpy())
    paths = []

    def save(fig, ax, name):
        shade(ax, spans, scale=scale)
        ax.legend(loc="upper right", fontsize=7, ncol=2)
        p = out_dir / name
        fig.tight_layout()
        fig.savefig(p, dpi=110)
        plt.close(fig)
        paths.append(p)

    for name, title, col, unit in _VECTOR_PLOTS:
        fig, ax = plt.subplots(figsize=(8, 4))
        for axis, colour in zip("xyz", ("C0", "C1", "C2")):
            ax.plot(t, ts[col.format(axis)], colour, lw=0.8, label=axis)
            if name == "angular_velocity.png":
                ax.plot(t, ts[f"omega_est_{axis}_deg_s"], colour + "--", lw=0.6)
        ax.set(title=f"{result.scenario_id}: {title}", xlabel=tlabel, ylabel=unit)
        ax.grid(alpha=0.3)
        save(fig, ax, name)

    for name, col, title in (
        ("pointing_accuracy.png", "pointing_error_deg", "Pointing error (camera boresight to target)"),
        ("attitude_error.png", "attitude_error_deg", "Attitude error angle, paper eq. (pointingerror)"),
    ):
        if ts[col].notna().any():
            fig, ax = plt.subplots(figsize=(8, 4))
            ax.semilogy(t, ts[col].clip(lower=1e-6), "k", lw=0.8)
            ax.axhline(1.0, color="r", ls="--", lw=0.8, label="1 deg requirement")
            ax.set(title=f"{result.scenario_id}: {title}", xlabel=tlabel, ylabel="deg")
            ax.grid(alpha=0.3, which="both")
            save(fig, ax, name)

    fig, ax = plt.subplots(figsize=(8, 4))
    for j, col in enumerate(c for c in ts.columns if c.startswith("h_wheel_") and c != "h_wheel_max_Nms"):
        ax.plot(t, ts[col] * 1e3, lw=0.8, label=f"wheel {j + 1}")
    ax.set(title=f"{result.scenario_id}: Reaction-wheel momentum", xlabel=tlabel, ylabel="mNms")
    ax.grid(alpha=0.3)
    save(fig, ax, "wheel_momentum.png")
    return paths


def write_tables(result: SimResult, out_dir: Path, *, spec=None, profile: str | None = None,
                 source_file: str | Path | None = None, formats: Sequence[str] = ("csv", "parquet")) -> list[Path]:
    """Write the case's tables: ``timeseries`` in each of ``formats`` (Parquet only when pyarrow
    is installed), ``events.csv``, ``peaks.csv``, ``schedule.csv`` and ``case.json`` (the case as
    ``run`` numbers it when ``spec``, a :class:`~gnbverify.execution.plan.CaseSpec`, is given)."""
    out_dir.mkdir(parents=True, exist_ok=True)
    written = []
    if "csv" in formats or not parquet_available():
        written.append(out_dir / "timeseries.csv")
        result.timeseries.to_csv(written[-1], index=False)
    if "parquet" in formats and parquet_available():
        written.append(out_dir / "timeseries.parquet")
        result.timeseries.to_parquet(written[-1], index=False)
    for name, frame, index in (("events", result.events, False), ("peaks", result.peaks, True),
                               ("schedule", result.schedule, False)):
        written.append(out_dir / f"{name}.csv")
        frame.to_csv(written[-1], index=index)
    case = {"scenario": result.scenario_id, "case": result.case, "seed": str(result.seed),
            "orbit_period_s": result.orbit_period_s, "wall_time_s": result.wall_time_s,
            "parameters_drawn": result.parameters_drawn, "parameters_built": result.parameters_built}
    if spec is not None:
        case.update({"case_id": spec.case_id, "profile": profile, "scenario_file": str(source_file),
                     "grid_point": spec.grid_point, "mc_index": spec.mc_index, "scenario_seed": spec.scenario_seed,
                     "grid_values": spec.grid_values})
    written.append(out_dir / "case.json")
    written[-1].write_text(json.dumps(case, indent=1, default=_plain), encoding="utf-8")
    return written


def write_case(result: SimResult, out_dir: Path, *, spec=None, profile: str | None = None,
               source_file: str | Path | None = None) -> list[Path]:
    """Write the case's tables (:func:`write_tables`: the time series as CSV and, with pyarrow,
    Parquet) and the plots."""
    return write_tables(result, out_dir, spec=spec, profile=profile, source_file=source_file) + plot_case(result, out_dir)


def parquet_available() -> bool:
    """Whether pyarrow is installed (the ``parquet`` extra)."""
    try:
        import pyarrow  # noqa: F401
    except ImportError:
        return False
    return True


def _plain(x):
    if isinstance(x, np.generic):
        return x.item()
    if isinstance(x, np.ndarray):
        return x.tolist()
    return str(x)


def _column_kinds() -> tuple[set[str], set[str], dict[str, tuple[str, ...]]]:
    """The log's label columns, its boolean columns, and the categories of its categorical ones."""
    from .closed_loop import LOG_FIELDS, column_names

    labels = {column_names(f, 1)[0] for f in LOG_FIELDS if f.labels is not None}
    booleans = {column_names(f, 1)[0] for f in LOG_FIELDS if f.boolean}
    categorical = {column_names(f, 1)[0]: f.categories for f in LOG_FIELDS if f.categorical}
    return labels, booleans, categorical


def read_timeseries(path: str | Path) -> pd.DataFrame:
    """A time-series table written by :func:`write_case` or kept by ``run --keep-timeseries``
    (Parquet, or CSV with the label columns read back as text, the flags as booleans and every
    float exactly as written), with the categorical columns (``mode``) as
    :func:`~gnbverify.simulation.simulate` gives them."""
    path = Path(path)
    labels, booleans, categorical = _column_kinds()
    if path.suffix == ".parquet":
        ts = pd.read_parquet(path)
    else:
        header = pd.read_csv(path, nrows=0).columns
        ts = pd.read_csv(path, converters={c: str for c in labels if c in header},
                         dtype={c: bool for c in booleans if c in header}, float_precision="round_trip")
    for column, categories in categorical.items():
        ts[column] = pd.Categorical(ts[column].astype(str), categories=categories)
    return ts


def timeseries_table(folder: str | Path) -> Path:
    """The time-series table of a written case: Parquet when there is one, else CSV."""
    folder = Path(folder)
    table = folder / "timeseries.parquet"
    return table if table.is_file() else folder / "timeseries.csv"


def load_case(folder: str | Path) -> SimResult:
    """The case :func:`write_tables` wrote into ``folder`` (``gnbverify simulate``'s output, or a
    case kept by ``run --keep-timeseries``), as a :class:`SimResult`: the checks evaluate on it
    exactly as on the simulated case (every float is read back bit for bit)."""
    folder = Path(folder)
    case = json.loads((folder / "case.json").read_text(encoding="utf-8"))
    peaks = pd.read_csv(folder / "peaks.csv", index_col="mode", float_precision="round_trip")
    schedule = pd.read_csv(folder / "schedule.csv", float_precision="round_trip", keep_default_na=False)
    schedule = schedule.astype({"target": str, "start_s": float})
    return SimResult(case["scenario"], int(case["case"]), int(case["seed"]), read_timeseries(timeseries_table(folder)),
                     pd.read_csv(folder / "events.csv", float_precision="round_trip"), float(case["orbit_period_s"]),
                     peaks=peaks, schedule=schedule, parameters_drawn=case.get("parameters_drawn", {}),
                     parameters_built=case.get("parameters_built", {}), wall_time_s=float(case.get("wall_time_s", 0.0)))
