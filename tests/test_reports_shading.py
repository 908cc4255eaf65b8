"""Which samples count, as the report's plots shade them: the modes a check's `modes:` names, its
windows (the scheduled time, the attitude sources, sunlit), and the intervals stored for the plot.
Synthetic logs (tests/test_harness_checks.py's make_result), so every expected value follows from
the construction."""

import numpy as np
import pytest

from gnbverify.checks import CHECKS
from gnbverify.checks.kinds import scheduled_mask
from gnbverify.execution.runner import Shading
from tests.test_harness_checks import DT, make_result


def _view(kind: str, result, **params):
    k = CHECKS[kind]
    return k.view(result, k.params.model_validate(params))


def test_intervals_are_the_runs_widened_by_half_a_log_step_and_clipped_to_the_log():
    t = np.arange(10) * 10.0
    mask = np.zeros(10, bool)
    mask[[0, 2, 3, 4, 7]] = True
    assert Shading(t).intervals(mask) == [[0.0, 5.0], [15.0, 45.0], [65.0, 75.0]]
    mask[:] = True
    assert Shading(t).intervals(mask) == [[0.0, 90.0]]
    assert Shading(t).intervals(np.zeros(10, bool)) == []


def test_the_modes_a_check_reads_are_shaded_and_nothing_else():
    n = 60
    mode = np.array(["ACQUIRE"] * 20 + ["TRACK"] * 30 + ["REPOINT"] * 10, dtype=object)
    r = make_result(n, mode=mode)
    v = _view("pointing_error", r, statistic="max")  # modes default: TRACK
    assert list(v.modes) == ["TRACK"] and v.windows == {}
    assert np.array_equal(v.modes["TRACK"], mode == "TRACK")
    v = _view("pointing_error", r, statistic="max", modes=["ACQUIRE", "REPOINT"])
    assert list(v.modes) == ["ACQUIRE", "REPOINT"] and np.array_equal(v.modes["REPOINT"], mode == "REPOINT")
    spans = Shading(r.timeseries["t_s"].to_numpy()).of(v.modes, v.windows)
    assert spans["modes"] == {"ACQUIRE": [[0.0, 19 * DT + DT / 2]], "REPOINT": [[50 * DT - DT / 2, 59 * DT]]}


def test_the_scheduled_time_is_a_window_not_a_mode():
    n = 120
    r = make_result(n, schedule=[("A", 0.0), ("B", 600.0)])
    v = _view("pointing_error", r, statistic="max", during="scheduled", acquisition="2 min")
    assert v.modes == {}
    (name, mask), = v.windows.items()
    assert name == "scheduled, after 2 min acquisition"
    assert np.array_equal(mask, scheduled_mask(r.timeseries["t_s"].to_numpy(), r.schedule, 120.0))
    t = r.timeseries["t_s"].to_numpy()
    assert not mask[(t < 120) | ((t >= 600) & (t < 720))].any() and mask[(t >= 720)].all()


def test_sources_sunlit_and_settled_windows():
    n = 40
    source = np.array(["QUEST"] * 25 + ["TRIAD"] * 15, dtype=object)
    r = make_result(n, ad_source=source, illumination=np.r_[np.ones(30), np.zeros(10)],
                    h_body_Nms=np.linspace(0.01, 0.0, n))
    v = _view("knowledge_error", r, statistic="percentile", percentile=50, sources=["QUEST"])
    assert np.array_equal(v.windows["estimate from QUEST"], source == "QUEST")
    v = _view("star_tracker_sun_angle", r)
    assert np.array_equal(v.windows["sunlit"], np.arange(n) < 30)
    assert _view("star_tracker_sun_angle", r, sunlit_only=False).windows == {}
    v = _view("detumble_time", r, momentum_max="3 mNms")
    assert np.array_equal(v.windows["|H| <= 3 mNms"], np.linspace(0.01, 0.0, n) <= 3e-3)
    assert pytest.approx(v.values) == np.linspace(0.01, 0.0, n)
