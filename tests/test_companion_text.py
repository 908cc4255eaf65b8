"""The TRACK-only value shown beside a scheduled-time verdict: a case without a TRACK sample has no
value (the check's inf), which must neither hide the other cases' worst nor pass for it."""

from types import SimpleNamespace

import numpy as np

from gnbverify.checks import CHECKS
from gnbverify.execution.harness import companion_text


def _req():
    return SimpleNamespace(id="R", cfg=SimpleNamespace(scenarios=["s"]), check=CHECKS["pointing_error"],
                           to_unit=np.degrees, unit="deg")


def _outcomes(values):
    return [SimpleNamespace(spec=SimpleNamespace(scenario_id="s"), companions={"R": {"TRACK only": v}})
            for v in values]


def test_a_case_without_a_sample_is_counted_not_taken_as_the_worst():
    text = companion_text(_req(), _outcomes([np.radians(0.5), np.inf, np.radians(2.0)]))
    assert text == "TRACK only: 2.0 deg (1 of 3 cases without a sample)"


def test_every_case_with_a_value_gives_the_worst_and_none_gives_no_number():
    assert companion_text(_req(), _outcomes([np.radians(0.5), np.radians(0.25)])) == "TRACK only: 0.5 deg"
    assert companion_text(_req(), _outcomes([np.inf, np.inf])) == "TRACK only: no sample in any case"
