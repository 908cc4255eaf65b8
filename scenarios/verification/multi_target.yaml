# Verification scenario: two targets in every orbit (seed paper, section Re-Pointing).
#
# The targets are the planner's candidates (schedule: planned, gnbverify/planning): for each case's
# geometry it finds, per orbit, when each target can be imaged (camera line of sight 100 km above
# the limb, camera Sun exclusion, star tracker available at the attitude the target needs) and
# schedules the slots: the most distinct targets with a 15 min window starting in the orbit, each
# window after the slew at the rate limit, the settling and the 10 min acquisition allowance of
# ADCS-PNT-001. Orbits are counted from 30 min (planner.orbits_from = ADCS-OBS-002's start);
# the run lasts three of them plus 27 min, so a window starting late in the third can finish (its
# acquisition allowance, 15 min and the planner's 1 min margin).
# The geometry is the mission's: the real orbit's local time of the node, the epoch (the season)
# over a year and the phase over the orbit, with the initial state, the inertia, the residual dipole
# and the per-case sensor and actuator errors, so ADCS-OBS-002 says what a planner achieves over
# the mission's geometries. Like pointing.yaml it starts after detumbling with the star tracker
# running.
id: multi_target_mc
description: Planned schedule of Tania Australis and Alpha Circini over 3 orbits, Monte Carlo over geometry and state
epoch: 2025-05-13T00:00:00
duration: 352 min
orbit:
  ltan: 2.35 h     # local time of the ascending node of NORAD 40020 (BRITE), its 2025-05-13 element set
flight_software:
  initial_mode: acquire
sensors:
  star_tracker:
    startup_time: 0 s
steps:
  log: 5 s
schedule: planned
planner: {orbits_from: 30 min}
targets:
  - name: Tania Australis
  - name: Alpha Circini
sweep:
  seed: 2
  monte_carlo:
    cases: {quick: 2, full: 852}    # full: zero-failure count for 99.73 % / 90 % (Hanson & Beard)
    dispersions:          # the dispersion catalogue: every entry with its source or reasoning
      - path: initial.quaternion   # after detumbling the attitude is anything
        distribution: uniform_rotation
      - path: initial.rate         # up to the flight software's detumble exit rate
        distribution: uniform_on_sphere
        magnitude: ["0 deg/s", "0.2 deg/s"]
      - path: epoch              # the season: a year of dates centred on the real element set's (2025-05-13),
        distribution: uniform    # at the real orbit's local time of the node (orbit.ltan above), instead of
        half_width: 182.625 day  # one equinox with the node over the whole circle
      - path: orbit.true_anomaly  # where in the orbit the phase starts: any
        distribution: uniform
        low: 0 deg
        high: 360 deg
      - path: spacecraft.inertia_kg_m2   # truth only: the flight software keeps the nominal tensor
        distribution: inertia
        moment_sigma: 0.05       # 5 % per principal moment, 1 sigma: the paper's tensor (Johnston-Lemke 2011) is a
        axis_sigma: 1.5 deg      # design value; issue 10 asks for ~5 % and 1-2 deg (mid-range taken)
      - path: spacecraft.residual_dipole
        distribution: normal
        sigma: 2 mA m^2          # per axis, about the documented [2, -1, 3] mA m^2 (1-10 mA m^2 the usual range)
      - path: spacecraft.com_offset
        distribution: normal
        sigma: 1 mm              # per axis, about the documented [2, -1, 3] mm (integration tolerance of a few mm)
      # --- per-case errors drawn from the case seed (not listed here: their sigmas are the
      # sensors:/spacecraft: defaults, README "Dispersions"): Sun sensors 0.3 deg face
      # misalignment per axis and 1 % focal-plane scale per sensor; magnetometer 80 nT bias per
      # axis, 0.5 % scale factors and 0.2 deg misalignment/non-orthogonality (3 x 3 around I);
      # star tracker 10 arcsec misalignment per axis; wheels 1 % torque scale and 0.2 deg axis
      # tilt each; torquers 5 % dipole scale and 1 deg misalignment; wheel friction 2 uNm
      # Coulomb + 2e-9 N m s/rad viscous left after the wheel's own speed loop (assumed: no
      # datasheet figure found; 20 uNm uncompensated fails ADCS-OBS-001, README "Dispersions").
      # The flight software knows none of them.
