# Requirements for the lifetime tests: a geometry-dependent child (the star tracker's smallest
# angle to the Sun while it slews and tracks) re-verified at epochs over a year. The tests rewrite
# TEST-ST-SUN's threshold.
requirements:
  - id: TEST-ST-SUN
    text: The star-tracker boresight shall stay more than THRESHOLD from the Sun.
    level: shall
    source: lifetime test
    method: analysis
    check: star_tracker_sun_angle
    params: {sunlit_only: false}
    threshold: 1 deg
    scenarios: [life_track]
  - id: TEST-LIFE
    text: TEST-ST-SUN shall hold over a year.
    level: shall
    source: lifetime test
    method: analysis
    check: lifetime
    params: {requirements: [TEST-ST-SUN], step_quick: 3 month, extremes: false, altitude_min: 300 km}
    threshold: 1 year
    scenarios: [life_track]
