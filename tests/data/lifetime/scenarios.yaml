# A tiny scenario for the lifetime tests (tests/test_lifetime_requirement.py): 20 min of
# acquisition and tracking from a fixed attitude, the star tracker already running, one case.
scenarios:
  - id: life_track
    description: acquisition of Alpha Circini for 20 min from a fixed attitude, at epochs across a year
    epoch: 2025-05-13T00:00:00
    duration: 20 min
    orbit:
      ltan: 2.35 h
    initial:
      rate: ["0.05 deg/s", "-0.03 deg/s", "0.02 deg/s"]
    flight_software:
      initial_mode: acquire
    sensors:
      star_tracker:
        startup_time: 0 s
    targets:
      - name: Alpha Circini
