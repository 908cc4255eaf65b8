# Assumption register for the sensitivity tests on tests/data/harness_requirements and
# tests/data/harness_scenarios (tiny_track, 3 quick cases of 20 min).
assumptions:
  # the loose requirement's 180 deg bound: the tiny cases start from random attitudes, so their
  # largest pointing error is far above 1 deg, and the low end must make the requirement fail
  - id: A-TEST-LOOSE-BOUND
    name: bound of the loose pointing requirement
    requirement: TEST-PNT-LOOSE
    path: threshold
    value: 180 deg
    range: [1 deg, 180 deg]
    basis: design_choice
    source: test register
    rationale: crosses the measured pointing error
  # the camera's Sun exclusion decides only when a target is observable: the pointing error of
  # every case must be the nominal one, bit for bit (same seeds), so nothing flips
  - id: A-TEST-CAM-SUN
    name: camera Sun exclusion
    path: camera_sun_exclusion
    value: 30 deg
    range: [20 deg, 45 deg]
    basis: design_choice
    source: test register
    rationale: observer-only value
