"""The checks' fast path (the log read as numpy columns and integer codes, masks shared per case)
against its definition (the time-series table, ``frame[name].isin(...)``, as the checks read
before and still read on a case loaded from its files).

A hand-made log of ten rows (10 s apart) with known modes, targets (two slots of the same
target), estimate sources and pointing errors, so every expected value follows from the
construction; then every check kind, in every reading, must give the same metric, companions and
plot series on the log's arrays as on its table (bit for bit), and the same after pickling."""

import pickle
from types import SimpleNamespace

import numpy as np
import pandas as pd
import pytest

from gnbverify.checks import CHECKS, MetricUndefined
from gnbverify.estimation.sources import Source
from gnbverify.execution.runner import Shading
from gnbverify.simulation import closed_loop as cl
from gnbverify.simulation.modes import MODES, Mode
from gnbverify.simulation.result import SimResult, TimeSeries
from gnbverify.simulation.run import peaks_frame, timeseries_log

N, DT = 10, 10.0
SLOTS = ("Alpha Circini", "Tania Australis", "Alpha Circini")
STARTS = (10.0, 60.0, 80.0)
M = Mode
MODE_ROWS = (M.DETUMBLE, M.ACQUIRE, M.ACQUIRE, M.TRACK, M.TRACK, M.TRACK, M.REPOINT, M.TRACK, M.TRACK, M.SAFE_HOLD)
TARGET_ROWS = (-1, 0, 0, 0, 0, 0, 1, 1, 2, 2)
S = Source
SOURCE_ROWS = (S.NONE, S.TRIAD, S.TRIAD, S.QUEST, S.QUEST, S.TRIAD, S.QUEST, S.QUEST, S.QUEST, S.TRIAD)
POINTING_DEG = (np.nan, 0.5, 0.2, 0.01, 0.02, 0.03, 0.4, 0.015, 0.005, 0.3)


def _rows() -> np.ndarray:
    rows = np.zeros(N, dtype=cl.LOG_ROW)
    rows["t"] = np.arange(N) * DT
    rows["mode"] = MODE_ROWS
    rows["target"] = TARGET_ROWS
    rows["ad_source"] = SOURCE_ROWS
    rows["pointing_error"] = np.radians(POINTING_DEG)
    rows["pointing_error_peak"] = 1.1 * rows["pointing_error"]
    rows["knowledge_error"] = np.radians(np.linspace(1.0, 10.0, N) / 3600.0)
    rows["knowledge_error_peak"] = 1.2 * rows["knowledge_error"]
    rows["knowledge_cross"] = 0.5 * rows["knowledge_error"]
    rows["knowledge_about"] = 0.25 * rows["knowledge_error"]
    rows["target_visible"] = [0, 1, 1, 1, 1, 1, 1, 1, 1, 0]
    rows["illumination"] = [1, 1, 1, 0, 0, 0.5, 1, 1, 1, 1]
    rows["h_body"] = [0.02, 0.01, 0.004, 0.002, 0.001, 0.001, 0.002, 0.0005, 0.0004, 0.0004]
    rows["h_wheel"][:, :3] = np.arange(3 * N).reshape(N, 3) * 1e-4 - 1e-3
    rows["wheel_torque"][:, :3] = np.sin(np.arange(3 * N)).reshape(N, 3) * 1e-3
    rows["dipole_demand"] = np.cos(np.arange(3 * N)).reshape(N, 3) * 0.1
    rows["st_sun_angle"] = np.radians(np.linspace(30.0, 120.0, N))
    return rows


def _peaks() -> pd.DataFrame:
    peaks = cl.new_peaks()
    for mode in (M.DETUMBLE, M.ACQUIRE, M.TRACK, M.REPOINT):
        peaks["ticks"][mode] = 5
        peaks["wheel_momentum"][mode] = 1e-3 * (1 + mode)
        peaks["pointing_error"][mode] = np.radians(0.1 * (1 + mode))
        peaks["st_sun_angle_sunlit"][mode] = np.radians(40.0 + mode)
    peaks["st_sun_angle_sunlit"][M.DETUMBLE] = np.nan  # a NaN extreme: the peak checks skip it, as pandas' min
    return peaks_frame(peaks)


def _case() -> SimpleNamespace:
    return SimpleNamespace(truth=SimpleNamespace(params={"n_wheels": 3}), slot_names=SLOTS)


def _result(log) -> SimResult:
    schedule = pd.DataFrame({"target": list(SLOTS), "start_s": list(STARTS)})
    return SimResult("synthetic", 0, 0, log, pd.DataFrame(columns=["t_s", "from_mode", "to_mode", "reason"]), 45.0,
                     peaks=_peaks(), schedule=schedule)


def _pair() -> tuple[SimResult, SimResult]:
    """The same case on the log's arrays and on its table (a separate table, built once)."""
    fast = _result(timeseries_log(_case(), _rows()))
    table = _result(timeseries_log(_case(), _rows()).frame)
    return fast, table


def test_label_masks_on_codes_are_the_tables_isin():
    log = timeseries_log(_case(), _rows())
    expected_track = np.array([m == M.TRACK for m in MODE_ROWS])
    assert np.array_equal(log.isin("mode", ("TRACK",)), expected_track)
    assert np.array_equal(log.isin("mode", ("TRACK", "ACQUIRE")),
                          np.array([m in (M.TRACK, M.ACQUIRE) for m in MODE_ROWS]))
    # a target with two slots: both slots' rows; "" is the row before the first slot
    assert np.flatnonzero(log.isin("target", ("Alpha Circini",))).tolist() == [1, 2, 3, 4, 5, 8, 9]
    assert np.flatnonzero(log.isin("target", ("",))).tolist() == [0]
    assert not log.isin("target", ("Vega",)).any()
    assert log.labels_present("target") == {"", "Alpha Circini", "Tania Australis"}
    table = TimeSeries.of_frame(log.frame)
    for name, labels in (("mode", ("TRACK",)), ("mode", MODES), ("ad_source", ("QUEST", "TRIAD")),
                         ("target", ("Tania Australis",)), ("st_status", ("OK",))):
        assert np.array_equal(log.isin(name, labels), table.isin(name, labels)), name
    assert log.labels_present("target") == table.labels_present("target")


def test_the_table_is_the_logs_columns_in_their_units():
    log = timeseries_log(_case(), _rows())
    frame = log.frame
    assert list(frame.columns) == log.columns
    assert isinstance(frame["mode"].dtype, pd.CategoricalDtype) and list(frame["mode"].cat.categories) == list(MODES)
    assert frame["mode"].astype(str).tolist() == [m.name for m in MODE_ROWS]
    assert frame["target"].tolist() == ["" if k < 0 else SLOTS[k] for k in TARGET_ROWS]
    assert frame["ad_source"].tolist() == [s.name for s in SOURCE_ROWS]
    assert frame["target_visible"].dtype == bool
    np.testing.assert_array_equal(frame["pointing_error_deg"].to_numpy(), np.degrees(np.radians(POINTING_DEG)))
    table = TimeSeries.of_frame(frame)
    for name in frame.columns:
        if name in ("mode", "target", "st_status", "ad_source"):
            continue
        dtype = bool if frame[name].dtype == bool else float
        assert np.array_equal(log.values(name, dtype), table.values(name, dtype), equal_nan=dtype is float), name
    assert len(log) == len(table) == N


def _call(name: str, **params):
    return CHECKS[name], CHECKS[name].params.model_validate(params)


CALLS = [
    _call("pointing_error", statistic="max"),
    _call("pointing_error", statistic="max", modes=["ACQUIRE", "TRACK", "SAFE_HOLD"]),
    _call("pointing_error", statistic="max", during="scheduled", acquisition="10 s"),
    _call("pointing_error", statistic="percentile", percentile=100.0, sources=["QUEST"]),
    _call("pointing_error", statistic="percentile", percentile=50.0, during="scheduled", acquisition="10 s"),
    _call("pointing_error", statistic="rms", window="20 s", during="scheduled", acquisition="0 s",
          sources=["QUEST", "TRIAD"]),
    _call("knowledge_error", statistic="rms", window="30 s", modes=["TRACK", "REPOINT"]),
    _call("knowledge_error", statistic="percentile", percentile=90.0, component="cross_boresight",
          during="scheduled", acquisition="0 s", sources=["QUEST"]),
    _call("knowledge_error", statistic="max", during="scheduled", acquisition="20 s"),
    _call("continuous_window", pointing_bound="0.1 deg"),
    _call("continuous_window", pointing_bound="0.1 deg", target="Tania Australis"),
    _call("continuous_window", pointing_bound="0.1 deg", target="Alpha Circini"),
    _call("targets_per_orbit", pointing_bound="1 deg", min_window="10 s"),
    _call("detumble_time", momentum_max="1 mN m s"),
    _call("wheel_momentum_peak", modes=["TRACK", "ACQUIRE"]),
    _call("wheel_torque_peak"),
    _call("dipole_peak", modes=["SAFE_HOLD"]),
    _call("star_tracker_sun_angle"),
    _call("star_tracker_sun_angle", sunlit_only=False, modes=["TRACK"]),
    _call("star_tracker_sun_angle", modes=["DETUMBLE", "REPOINT"]),
]


def _outcome(result: SimResult, kind, params) -> tuple:
    try:
        metric = kind.evaluate(result, params)
        companions = kind.companion_values(result, params)
    except MetricUndefined as exc:
        metric, companions = f"undefined: {exc}", {}
    view = kind.view(result, params)
    shade = Shading(result.log.values("t_s")).of(view.modes, view.windows)
    return metric, companions, view.values, view.label, shade


@pytest.mark.parametrize("kind, params", CALLS, ids=[f"{k.name}-{i}" for i, (k, _) in enumerate(CALLS)])
def test_every_check_gives_the_same_on_the_logs_arrays_as_on_its_table(kind, params):
    fast, table = _pair()
    a, b = _outcome(fast, kind, params), _outcome(table, kind, params)
    assert a[0] == b[0] or (a[0] != a[0] and b[0] != b[0])
    assert a[1] == b[1] and a[3] == b[3] and a[4] == b[4]
    assert a[2].dtype == b[2].dtype and np.array_equal(a[2], b[2], equal_nan=True)
    # asked again on the same case (the shared masks), and after a round trip through pickle
    # (how a worker returns a kept case)
    assert _outcome(fast, kind, params)[:2] == a[:2]
    again = pickle.loads(pickle.dumps(fast))
    assert _outcome(again, kind, params)[:2] == a[:2]


def test_known_answers_of_the_hand_made_case():
    fast, _ = _pair()

    def metric(i):
        kind, params = CALLS[i]
        return kind.evaluate(fast, params)

    # TRACK's per-mode running maximum (0.3 deg), not the log
    assert metric(0) == pytest.approx(np.radians(0.3), rel=1e-15)
    # the larger of ACQUIRE's (0.2 deg) and TRACK's; SAFE_HOLD saw no tick
    assert metric(1) == pytest.approx(np.radians(0.3), rel=1e-15)
    # scheduled after 10 s: rows 2-5 (slot 1), 7 (slot 2), 9 (slot 3); peak-hold column = 1.1 x error
    assert metric(2) == pytest.approx(1.1 * np.radians(0.3), rel=1e-15)
    # TRACK rows 3, 4, 5, 7, 8 estimated by QUEST: 3, 4, 7, 8
    assert metric(3) == pytest.approx(np.radians(0.02), rel=1e-15)
    # imaging (visible, < 0.1 deg, QUEST): rows 3-4 (10 s, in the orbit [0, 45 s)) and 7-8
    # (10 s, in [45, 90 s)); Tania Australis only row 7; Alpha Circini rows 3-4 and 8
    assert (metric(9), metric(10), metric(11)) == (10.0, 0.0, 0.0)
    # |H| <= 1 mNms from row 7 (t = 70 s) to the end
    assert metric(13) == 70.0
    # the wheel-momentum peaks of TRACK (3 mNms) and ACQUIRE (2 mNms)
    assert metric(14) == pytest.approx(3e-3, rel=1e-15)
    # no tick in SAFE_HOLD among the peaks: undefined
    with pytest.raises(MetricUndefined):
        metric(16)
    # sunlit Sun angle: ACQUIRE's 41 deg is the smallest of the controlled modes; DETUMBLE's NaN is skipped
    assert metric(17) == pytest.approx(np.radians(41.0), rel=1e-15)
    assert metric(19) == pytest.approx(np.radians(43.0), rel=1e-15)


def test_shared_masks_are_read_only_and_kept_per_case():
    fast, _ = _pair()
    mask = fast.log.isin("mode", ("TRACK",))
    assert mask is fast.log.isin("mode", ["TRACK"])
    with pytest.raises(ValueError):
        mask[0] = True
    with pytest.raises(ValueError):
        fast.log.values("t_s")[0] = 1.0
    with pytest.raises(TypeError):
        fast.log.values("mode")
    given = TimeSeries({"t_s": np.arange(3.0)})  # a column given as an array, not a function
    with pytest.raises(ValueError):
        given.values("t_s")[0] = 1.0
    kind, params = CALLS[2]
    kind.evaluate(fast, params)
    assert ("scheduled", 10.0) in fast._shared
    # a case made from another (dataclasses.replace) starts with nothing shared: its schedule may differ
    import dataclasses

    other = dataclasses.replace(fast, schedule=pd.DataFrame({"target": ["Tania Australis"], "start_s": [50.0]}))
    assert not other._shared
    assert kind.evaluate(other, params) == pytest.approx(1.1 * np.radians(0.4), rel=1e-15)


def test_shading_of_a_case_is_each_masks_own_intervals():
    t = np.arange(N) * DT
    masks = [np.array([m == mode for m in MODE_ROWS]) for mode in Mode] + [np.ones(N, bool), np.zeros(N, bool)]
    shading = Shading(t)
    for _ in range(2):  # the second pass reads what the first found
        for m in masks:
            spans = shading.intervals(m)
            assert spans == Shading(t).intervals(m)  # a new one finds the same
            spans.append([0.0, 0.0])  # a caller's list is its own
    assert shading.intervals(masks[Mode.TRACK]) == [[25.0, 55.0], [65.0, 85.0]]
