# Assumption register: every value the verification uses that the seed paper does not give.
#
# Each entry names the value (a scenario field, applied to every scenario the requirements use
# unless `scenarios:` restricts it, or a requirement's own threshold / check parameter), the
# value used, a plausible range (or, for a choice, its alternatives), where the value comes from
# (basis: literature | hardware | paper_reading | design_choice, and the source in words) and why
# the range is plausible. The loader refuses an unknown path, units that do not fit the field, a
# value outside its own range, and a value that is not the one the scenarios or the requirement
# use. `gnbverify run requirements/ --profile sensitivity` re-verifies every requirement an entry
# can affect at each end of its range (one assumption at a time, the rest nominal); see the
# README, "Assumptions and sensitivity". Schema: gnbverify/checks/assumptions.py.
#
# Not in the register: the tracker's 10 tracked / 4 needed stars (max_tracked 10 is the paper's
# "> 9", min_stars 4 the paper's "four stars in the FOV").
assumptions:
  # ------------------------------------------------------------------ star tracker
  - id: A-ST-FOV
    name: star-tracker field of view (full cone)
    path: sensors.star_tracker.fov
    value: 30 deg
    range: [20 deg, 40 deg]
    basis: hardware
    source: >-
      Our assumption: the paper names the AeroAstro MST but gives no field of view and we found no
      published MST figure. 30 deg is typical of the miniature "coarse" trackers of that generation.
    rationale: >-
      Current nanosatellite trackers use 17-22 deg (Muruganandan et al. 2017, "Development of the
      Arcsecond Pico Star Tracker", Trans. JSASS 60(6) 355-365; a 22.5 x 17 deg sensor in Hindawi
      IJAE 2013 505720); wide-field CubeSat designs reach 50 x 26 deg (Erlank, iCubeSat 2013). 20 deg
      with the V 5.5 limit held is the pessimistic end (fewer stars), 40 deg the optimistic one.

  - id: A-ST-SUN
    name: star-tracker Sun exclusion half-angle
    path: sensors.star_tracker.sun_exclusion
    value: 45 deg
    range: [30 deg, 60 deg]
    basis: hardware
    source: >-
      Our assumption, typical of nanosatellite trackers (30-45 deg quoted by small-tracker data
      sheets); the MST's is not published. The derived requirement ADCS-ST-001 uses the same number
      (A-REQ-ST-SUN).
    rationale: >-
      30 deg: a long baffle of a modern nano tracker; 60 deg: a short baffle on a 375 g unit. Also
      changes when the camera can image (the imaging window needs the tracker out of the Sun).

  - id: A-ST-EARTH
    name: star-tracker exclusion above the sunlit Earth
    path: sensors.star_tracker.earth_exclusion
    value: 25 deg
    range: [15 deg, 35 deg]
    basis: hardware
    source: >-
      Our assumption (typical nanosatellite figure, 15-30 deg); the MST's is not published. Applied
      above the sunlit limb raised by atmosphere_height (A-ST-LIMB).
    rationale: >-
      The APST baffle was designed to a 27 deg exclusion (Muruganandan et al. 2017); 15 deg is a
      tracker that only needs the limb out of its 15 deg half field, 35 deg a conservative baffle.

  - id: A-ST-LIMB
    name: height of the bright atmosphere on the sunlit limb (star tracker)
    path: sensors.star_tracker.atmosphere_height
    value: 100 km
    range: [50 km, 200 km]
    basis: design_choice
    source: >-
      Ours: the sunlit atmosphere (scattering, airglow) taken up to 100 km, as for the camera's
      limb margin (A-CAM-LIMB).
    rationale: >-
      From the dense lower atmosphere (50 km) to twice the nominal height.

  - id: A-ST-DARK
    name: star-tracker exclusion above the dark Earth
    path: sensors.star_tracker.dark_earth_exclusion
    value: 15 deg
    range: [5 deg, 25 deg]
    basis: literature
    source: >-
      The tracker's half field of view above the hard limb (gnbverify/sensors/star_tracker.py):
      the dark Earth only occults stars; observatories in low orbit keep far less from the dark
      limb than from the bright one (HST 7.6 deg against 15.5 deg, HST Primer; Chandra none).
    rationale: >-
      5 deg: HST's dark-limb margin (star identification on a partly occulted field); 25 deg: the
      sunlit value, a baffle that cannot tell night from day (the former single exclusion).

  - id: A-ST-DARK-LIMB
    name: height of the occulting dark limb above the Earth's surface
    path: sensors.star_tracker.dark_limb_height
    value: 0 km
    range: [0 km, 100 km]
    basis: design_choice
    source: >-
      Ours: the night air does not blind; only the solid Earth occults.
    rationale: >-
      Up to the sunlit value, the former single limb raised by 100 km.

  - id: A-ST-MOON
    name: star-tracker Moon exclusion half-angle
    path: sensors.star_tracker.moon_exclusion
    value: 20 deg
    range: [10 deg, 30 deg]
    basis: design_choice
    source: >-
      Ours: the 15 deg half field plus a 5 deg baffle margin, Moon phase neglected.
    rationale: >-
      10 deg: a tracker that tolerates the Moon at the field's edge (a thin crescent); 30 deg: a full
      Moon with a short baffle.

  - id: A-ST-STARTUP
    name: star-tracker start-up time after power-on
    path: sensors.star_tracker.startup_time
    value: 60 min
    range: [1 min, 60 min]
    basis: paper_reading
    source: >-
      Seed paper, section Detumbling Maneuver: "maximum time 60 minutes", taken as the worst case.
      The pointing scenarios start with the tracker running (0 s), so only the detumbling scenario
      carries it.
    rationale: >-
      60 min is the paper's maximum; a tracker that boots and solves lost-in-space within a minute
      is the other end.
    scenarios: [detumble_mc]

  - id: A-ST-RATE
    name: largest body rate at which the star tracker tracks
    path: sensors.star_tracker.max_rate
    value: 1 deg/s
    range: [0.5 deg/s, 2 deg/s]
    basis: hardware
    source: >-
      Our assumption; nanosatellite tracker studies target arcsecond accuracy at body rates up to
      1 deg/s (Enright et al. 2013, "Optical trades for evolving a small arcsecond star tracker",
      IEEE Aerospace Conference, on the Sinclair ST-16).
    rationale: >-
      0.5 deg/s: a tracker whose star images smear earlier; 2 deg/s: a short-exposure design such
      as AeroAstro's FAR-MST variant, developed to extend the MST's rate range.

  - id: A-ST-NOISE
    name: star-tracker per-star direction noise (1 sigma per axis)
    path: sensors.star_tracker.star_sigma
    value: 70 arcsec
    range: [23 arcsec, 216 arcsec]
    basis: paper_reading
    source: >-
      Our reading of the paper's "accuracy +-70 arc seconds" (table starssens) as 3 sigma of the
      solution with 9-10 stars: 70 arcsec per star gives 70 / sqrt(9.5) = 23 arcsec (1 sigma) across
      the boresight.
    rationale: >-
      The two other readings of the same figure: +-70 arcsec as the per-star 3 sigma (23 arcsec per
      star), and +-70 arcsec as the solution's 1 sigma (70 sqrt(9.5) = 216 arcsec per star).

  - id: A-ST-MISALIGN
    name: star-tracker mounting misalignment (1 sigma per axis)
    path: sensors.star_tracker.misalignment_sigma
    value: 10 arcsec
    range: [0 arcsec, 60 arcsec]
    basis: design_choice
    source: >-
      Ours: a residual after ground calibration of the tracker-to-camera alignment; the paper gives
      none.
    rationale: >-
      0: a perfect calibration; 60 arcsec: a calibration that leaves thermal and launch shifts of
      a bracket mounted to +-1 arcmin.

  - id: A-ST-VMAG
    name: star-tracker limiting visual magnitude
    path: sensors.star_tracker.vmag_limit
    value: 5.5
    range: [4.5, 6.5]
    basis: hardware
    source: >-
      Our assumption; the paper gives none. With a 30 deg field, V 5.5 keeps 10 or more stars in view
      over most of the sky.
    rationale: >-
      Full-sky coverage with a 17-22 deg field needs V 5.85-5.35 (Muruganandan et al. 2017); a
      less sensitive early miniature tracker 4.5, a modern one 6.5.

  - id: A-ST-MOUNT
    name: star-tracker boresight in body axes
    path: sensors.star_tracker.boresight
    value: [0, 0, 1]
    value_name: "+z"
    alternatives: {"-z": [0, 0, -1], "+y": [0, 1, 0], "-y": [0, -1, 0]}
    basis: design_choice
    source: >-
      Ours: the paper gives no mounting; +z is normal to the camera's +x boresight.
    rationale: >-
      Every face normal to the camera is a possible mounting; -x (opposite the camera) is left out:
      a roll about the camera axis does not move a tracker on that axis, so no roll law can keep it
      clear (sun_avoiding refuses it).

  # ------------------------------------------------------------------ Sun sensors, magnetometer
  - id: A-SS-BIAS
    name: Sun-sensor bias share of the 1.25 deg RMS (1 sigma per axis)
    path: sensors.sun_sensors.bias_sigma
    value: 0.3 deg
    range: [0 deg, 0.85 deg]
    basis: design_choice
    source: >-
      Ours: the paper gives the total "< 1.25 deg RMS" only; we split it into 0.3 deg per-axis bias
      (mounting, calibration), 0.82 deg per-axis white noise and the 0.422 deg pixel quantisation.
    rationale: >-
      From all noise (no bias) to almost all bias (0.85 deg leaves 0.17 deg of white noise in the
      same 1.25 deg RMS).

  - id: A-MAG-NOISE
    name: magnetometer white noise (1 sigma per axis)
    path: sensors.magnetometer.noise_sigma_nT
    value: 80
    range: [20, 250]
    basis: paper_reading
    source: >-
      Our reading of the paper's "+-1 deg" as 3 sigma at the weakest field on this orbit (20 uT):
      349 nT, split into 80 nT noise and 80 nT bias per axis.
    rationale: >-
      20 nT: a calibrated boom magnetometer (our assumption for the low end; commercial AMR sensors
      have a noise floor of a few nT); 250 nT: the +-1 deg read as 1 sigma at 20 uT.

  - id: A-MAG-BIAS
    name: magnetometer bias (1 sigma per axis, drawn per case)
    path: sensors.magnetometer.bias_sigma_nT
    value: 80
    range: [20, 250]
    basis: paper_reading
    source: >-
      The same reading of "+-1 deg" as A-MAG-NOISE (the bias half of it).
    rationale: >-
      As A-MAG-NOISE: an in-orbit calibrated sensor to the 1 sigma reading of +-1 deg.

  - id: A-MAG-DUTY
    name: fraction of each tick the magnetorquers are off for the magnetometer
    path: flight_software.magnetometer_duty
    value: 0.1
    range: [0.02, 0.5]
    basis: design_choice
    source: >-
      Ours: the magnetorquers are switched off for the magnetometer's sample, 100 ms of the 1 s
      tick. We found no published duty cycle for the GNB; CubeSat designs commonly time-share
      sampling and actuation this way.
    rationale: >-
      20 ms (a fast sample with a quickly decaying coil) to half of every tick (alternating sample
      and actuation periods).

  # ------------------------------------------------------------------ spacecraft, environment
  - id: A-SC-DIPOLE
    name: residual magnetic dipole (nominal; dispersed by 2 mA m^2 about it)
    path: spacecraft.residual_dipole
    value: [2 mA m^2, -1 mA m^2, 3 mA m^2]
    range: [[0 mA m^2, 0 mA m^2, 0 mA m^2], [10 mA m^2, -5 mA m^2, 15 mA m^2]]
    basis: design_choice
    source: >-
      Ours (gnbverify/spacecraft: a magnetically clean 7 kg bus); the paper gives none.
    rationale: >-
      Nanosatellite residual dipoles are of order 1e-3 to 1e-2 A m^2 (characterised on orbit and on
      the ground, e.g. Springmann, Cutler & Bahcivan, AIAA 2010-7518, RAX; no figure taken from it):
      from none to five times the nominal (|m| = 19 mA m^2).

  - id: A-SC-COM
    name: centre-of-mass offset from the geometric centre
    path: spacecraft.com_offset
    value: [2 mm, -1 mm, 3 mm]
    range: [[0 mm, 0 mm, 0 mm], [10 mm, -5 mm, 15 mm]]
    basis: design_choice
    source: >-
      Ours (gnbverify/spacecraft); the paper gives none.
    rationale: >-
      From a balanced bus to five times the nominal (19 mm), inside the 2 cm a CubeSat may have
      (CubeSat Design Specification Rev. 14.1, Cal Poly 2022).

  - id: A-SC-SPEC
    name: specular reflectivity of the faces
    path: spacecraft.specular_reflectivity
    value: 0.05
    range: [0.0, 0.3]
    basis: design_choice
    source: >-
      Ours: solar cells and black anodised panels; the paper gives none.
    rationale: >-
      From none to the specular share of cover glass at grazing incidence.

  - id: A-SC-DIFF
    name: diffuse reflectivity of the faces
    path: spacecraft.diffuse_reflectivity
    value: 0.10
    range: [0.0, 0.4]
    basis: design_choice
    source: >-
      Ours; the paper gives none.
    rationale: >-
      From a black body to bare aluminium panels.

  - id: A-ENV-DENSITY
    name: atmospheric density scale on the exponential model
    path: models.density_scale
    value: 1.0
    range: [0.1, 8.0]
    basis: literature
    source: >-
      Vallado's exponential model (table 8-4) unscaled: 7.3e-14 kg/m^3 at 650 km.
    rationale: >-
      NRLMSISE-00 at the ECSS-E-ST-10-04C low and high activity levels gives 7.5e-15 and
      5.9e-13 kg/m^3 at 650 km (README, Two-year life): 0.1 to 8 times the exponential model.

  # ------------------------------------------------------------------ imaging (observer only)
  - id: A-CAM-SUN
    name: camera Sun exclusion half-angle
    path: camera_sun_exclusion
    value: 30 deg
    range: [20 deg, 45 deg]
    basis: design_choice
    source: >-
      Ours; the paper gives none (BRITE's 24 deg field with a short baffle).
    rationale: >-
      20 deg: a long baffle; 45 deg: a short one. Decides only when a target can be imaged.
    requirements: [ADCS-OBS-001, ADCS-OBS-002]

  - id: A-CAM-LIMB
    name: height above the Earth a target's line of sight must clear
    path: earth_limb_margin
    value: 100 km
    range: [0 km, 200 km]
    basis: design_choice
    source: >-
      Ours: the bright atmosphere (airglow, scattering) up to 100 km.
    rationale: >-
      From the hard limb to twice the nominal height. Decides only when a target can be imaged.
    requirements: [ADCS-OBS-001, ADCS-OBS-002]

  # ------------------------------------------------------------------ flight software
  - id: A-FSW-ROLL
    name: desired-attitude roll about the camera boresight
    path: flight_software.desired_attitude
    value: sun_earth_avoiding
    alternatives: [sun_avoiding, paper]
    basis: design_choice
    source: >-
      Ours: the paper's desired quaternion (eq. desiredquaternion) fixes only the boresight, its roll
      being the minimal rotation from ECI x, blind to the tracker; sun_earth_avoiding picks the roll
      that keeps the tracker clear of the Sun and the sunlit Earth over the coming orbit.
    rationale: >-
      The alternatives are our earlier law (the tracker turned away from the Sun only) and the
      paper's own.

  - id: A-FSW-ABERR
    name: onboard aberration correction of the catalogue stars
    path: flight_software.aberration_correction
    value: true
    alternatives: [false]
    basis: design_choice
    source: >-
      Ours: the flight software aberrates its catalogue for the spacecraft's velocity (the truth's
      stars are seen from the moving spacecraft); the paper does not mention aberration.
    rationale: >-
      Without the correction (the paper's implicit design) about 20 arcsec of annual and 5 arcsec of
      orbital aberration stay in the attitude.

  - id: A-FSW-BLIND
    name: what the wheel modes do with no attitude measured and a TRIAD-differenced rate
    path: flight_software.blind_rate
    value: keep
    alternatives: [zero, hold_wheels]
    basis: paper_reading
    source: >-
      Our reading of the paper's "last estimate propagated with the last rate" (section Attitude
      Determination): the carried rate keeps steering (gnbverify/simulation/flight_software.py).
    rationale: >-
      The alternatives are ours: reset the rate estimate and hold the propagated attitude, or stop
      torquing until a rate is measured again.

  - id: A-FSW-DET-BLIND
    name: detumbling while the rate is not measured
    path: flight_software.detumble_blind
    value: bdot
    alternatives: [hold]
    basis: design_choice
    source: >-
      Ours (issue 9): B-dot on the magnetometer's own field derivative while no rate is measured.
    rationale: >-
      The alternative switches the torquers off until the rate is measured again.

  - id: A-FSW-WN
    name: tracking-loop natural frequency (star tracker)
    path: flight_software.natural_frequency
    value: 0.1 rad/s
    range: [0.05 rad/s, 0.2 rad/s]
    basis: design_choice
    source: >-
      Ours: the paper's law (eq. trackinglaw) gives no gains; k_A and k_w follow from this and the
      damping.
    rationale: >-
      Half and twice the nominal: slower than the 1 Hz loop by a factor 60-120 either way.

  - id: A-FSW-DAMP
    name: tracking-loop damping ratio
    path: flight_software.damping
    value: 0.9
    range: [0.7, 1.2]
    basis: design_choice
    source: >-
      Ours; the paper gives no gains.
    rationale: >-
      From the usual 0.7 to an overdamped 1.2.

  - id: A-FSW-WN-COARSE
    name: slew/track natural frequency while the attitude comes from TRIAD
    path: flight_software.coarse_natural_frequency
    value: 0.02 rad/s
    range: [0.01 rad/s, 0.05 rad/s]
    basis: design_choice
    source: >-
      Ours: the paper uses one set of gains; differenced TRIAD attitudes through the fine gains spun
      the body up (README, Closed-loop simulation).
    rationale: >-
      Half to 2.5 times the nominal, all well below the fine 0.1 rad/s.

  - id: A-FSW-SLEW
    name: slew-rate limit of the attitude term
    path: flight_software.max_slew_rate
    value: 0.8 deg/s
    range: [0.4 deg/s, 1.0 deg/s]
    basis: design_choice
    source: >-
      Ours: the paper's unlimited law peaks at ~3 deg/s on a large slew and blinds the 1 deg/s
      tracker; 0.8 deg/s keeps it tracking.
    rationale: >-
      From half the nominal to the tracker's own rate limit.

  - id: A-FSW-TRK-IN
    name: estimated boresight error below which TRACK is entered
    path: flight_software.track_enter_angle
    value: 0.5 deg
    range: [0.2 deg, 1.0 deg]
    basis: design_choice
    source: >-
      Ours; the paper has no mode logic.
    rationale: >-
      From 0.2 deg to the 1 deg pointing requirement itself.

  - id: A-FSW-TRK-OUT
    name: estimated boresight error above which TRACK falls back to ACQUIRE
    path: flight_software.track_exit_angle
    value: 2 deg
    range: [1 deg, 5 deg]
    basis: design_choice
    source: >-
      Ours; the paper has no mode logic.
    rationale: >-
      From the 1 deg requirement to a lenient 5 deg.

  - id: A-FSW-DET-RATE
    name: body rate below which detumbling may end
    path: flight_software.detumble_exit_rate
    value: 0.2 deg/s
    range: [0.1 deg/s, 0.5 deg/s]
    basis: design_choice
    source: >-
      Ours; the paper's detumbling ends at an "asymptotic zero condition".
    rationale: >-
      Half to 2.5 times the nominal (the rate-noise floor of differenced TRIAD is ~0.07 deg/s).

  - id: A-FSW-DET-HOLD
    name: time the exit conditions must hold before detumbling ends
    path: flight_software.detumble_exit_hold
    value: 60 s
    range: [10 s, 300 s]
    basis: design_choice
    source: >-
      Ours; the paper has no mode logic.
    rationale: >-
      From ten flight-software ticks to five minutes.

  - id: A-FSW-DET-H
    name: total body momentum below which detumbling may end
    path: flight_software.detumble_exit_momentum
    value: 24 mNms
    range: [12 mNms, 27 mNms]
    basis: design_choice
    source: >-
      Ours: 80 % of one wheel's 30 mNms capacity (paper table rw), leaving margin for the slew.
    rationale: >-
      From 40 % to 90 % of one wheel.

  - id: A-FSW-SAFE
    name: persistent body rate that trips safe hold
    path: flight_software.safe_hold_rate
    value: 3 deg/s
    range: [2 deg/s, 5 deg/s]
    basis: design_choice
    source: >-
      Ours; the paper mentions safe hold (section Detumbling Maneuver) without a threshold.
    rationale: >-
      Above the 1 deg/s B-dot switch and the tracker's 1 deg/s limit, below a tumble.

  - id: A-FSW-FILTER
    name: cut-off of the rate filter F1
    path: flight_software.rate_filter_cutoff_hz
    value: 0.1
    range: [0.03, 0.3]
    basis: design_choice
    source: >-
      Ours: the paper's F1 and F2 are "optimally tuned" without values.
    rationale: >-
      A third to three times the nominal, below the 0.5 Hz Nyquist frequency of the 1 Hz loop.

  - id: A-FSW-DESAT
    name: gain of the cross-product momentum dumping law [1/s]
    path: flight_software.desaturation_gain
    value: 1.0e-3
    range: [3.0e-4, 3.0e-3]
    basis: design_choice
    source: >-
      Ours (the cross-product law replaces the paper's eq. satur, see README).
    rationale: >-
      A third to three times the nominal (time constants of 5.6 to 0.9 h).

  - id: A-FSW-POS
    name: onboard orbit-knowledge error beyond the SGP4 fit (radial, along-track, cross-track)
    path: flight_software.position_error_rsw
    value: [0 km, 0 km, 0 km]
    range: [[0 km, 0 km, 0 km], [1 km, 5 km, 1 km]]
    basis: literature
    source: >-
      Ours: the onboard TLE is fitted to the true orbit at the epoch and propagated with SGP4
      (paper: "from TLEs"), with no further error.
    rationale: >-
      Published TLEs are good to ~0.6 km RMS (2 km at most) within a week of their epoch (EUMETSAT,
      Metop TLE notes) and their along-track error grows by 0.5-2 km a day (operators' notes): 5 km
      along track is a TLE a few days old.

  # ------------------------------------------------------------------ actuator and sensor errors, orbit
  - id: A-RW-FRIC
    name: Coulomb friction left on each wheel after its speed loop
    path: spacecraft.wheel_coulomb_friction
    value: 0.002 mNm
    range: [0 mNm, 0.02 mNm]
    basis: hardware
    source: >-
      Ours: a bearing friction of ~20 uNm (1 % of the 2 mNm maximum torque; no figure of the
      Sinclair/SFL 30 mNms wheel was found) of which the wheel's own speed loop compensates ~90 %.
    rationale: >-
      From a perfect speed loop to none at all (the whole 20 uNm reaches the body; the paper's PD
      law then keeps a standing error of friction over k_p).

  - id: A-RW-VISC
    name: viscous friction left on each wheel
    path: spacecraft.wheel_viscous_friction
    value: 2e-9 N m s/rad
    range: [0 N m s/rad, 1e-7 N m s/rad]
    basis: hardware
    source: >-
      Ours: 10 % residual of an assumed 2e-8 N m s/rad (1.2 uNm at 5,600 rpm); no wheel data.
    rationale: >-
      From none to 60 uNm at a full wheel, the drag of an uncompensated small wheel.

  - id: A-RW-SCALE
    name: wheel torque scale error (1 sigma, per wheel and case)
    path: spacecraft.wheel_torque_scale_sigma
    value: 0.01
    range: [0.0, 0.05]
    basis: hardware
    source: >-
      Ours: motor torque constant and current-sense error of a small wheel drive.
    rationale: >-
      Typical 0.5-5 % for open-loop torque command of a brushless wheel.

  - id: A-RW-TILT
    name: wheel spin-axis misalignment (1 sigma per axis)
    path: spacecraft.wheel_misalignment_sigma
    value: 0.2 deg
    range: [0 deg, 0.5 deg]
    basis: hardware
    source: >-
      Ours: mounting tolerance of a tray-mounted wheel.
    rationale: >-
      0.1-0.5 deg is the usual mechanical tolerance without alignment measurement.

  - id: A-MTQ-SCALE
    name: torquer dipole scale error (1 sigma, per coil and case)
    path: spacecraft.magnetorquer_scale_sigma
    value: 0.05
    range: [0.0, 0.1]
    basis: hardware
    source: >-
      Ours: coil resistance with temperature under voltage drive, area and turns.
    rationale: >-
      2-10 % is typical of panel coils driven without current feedback.

  - id: A-MTQ-TILT
    name: torquer triad misalignment (1 sigma per off-diagonal element)
    path: spacecraft.magnetorquer_misalignment_sigma
    value: 1 deg
    range: [0 deg, 2 deg]
    basis: hardware
    source: >-
      Ours: panel-mounted coils.
    rationale: >-
      0.5-2 deg for coils wound on or glued to panels.

  - id: A-SS-SCALE
    name: Sun-sensor focal-plane scale error (1 sigma, per sensor and case)
    path: sensors.sun_sensors.scale_factor_sigma
    value: 0.01
    range: [0.0, 0.03]
    basis: hardware
    source: >-
      Ours: pinhole height over the detector, calibration residual.
    rationale: >-
      A well calibrated sensor to an uncalibrated 3 % (0.9 deg at 45 deg off-axis).

  - id: A-MAG-SCALE
    name: magnetometer scale-factor error (1 sigma per axis)
    path: sensors.magnetometer.scale_factor_sigma
    value: 0.005
    range: [0.0, 0.02]
    basis: literature
    source: >-
      Ours, for a calibrated magnetometer (Springmann & Cutler 2012's linear model).
    rationale: >-
      From perfect calibration to the 2 % of an uncalibrated magnetoresistive sensor.

  - id: A-MAG-TILT
    name: magnetometer misalignment and non-orthogonality (1 sigma per off-diagonal element)
    path: sensors.magnetometer.misalignment_sigma
    value: 0.2 deg
    range: [0 deg, 1 deg]
    basis: literature
    source: >-
      Ours, for a calibrated boom magnetometer (Springmann & Cutler 2012).
    rationale: >-
      A boom that deploys to 1 deg is the pessimistic end.

  - id: A-ORB-LTAN
    name: local time of the ascending node
    path: orbit.ltan
    value: 2.35 h
    range: [1.5 h, 3.5 h]
    basis: literature
    scenarios: [pointing_mc, multi_target_mc, detumble_mc]
    source: >-
      Ours: the paper gives no node; 2.35 h is the mean local time of the ascending node of NORAD
      40020 in its element set of 2025-05-13 (gnbverify/data), eleven years after launch.
    rationale: >-
      The paper's orbit is not Sun-synchronous (J2 turns its node 0.94 deg/day against the Sun's
      0.99): the local time drifts about 0.2 h a month, so any value over the two years.

  # ------------------------------------------------------------------ requirement readings
  - id: A-REQ-DET-HMAX
    name: absorbable momentum that counts as detumbled
    requirement: ADCS-DET-001
    path: params.momentum_max
    value: 3 mNms
    range: [1.5 mNms, 6 mNms]
    basis: design_choice
    source: >-
      Ours: the paper's "low enough to be absorbed by reaction wheels" read as 10 % of one wheel's
      30 mNms (requirements/mission.yaml).
    rationale: >-
      5 % to 20 % of a wheel: what a wheel set keeps free for the slew and the stored disturbance
      momentum.

  - id: A-REQ-DET-TIME
    name: detumbling time bound
    requirement: ADCS-DET-001
    path: threshold
    value: 9 h
    range: [6 h, 12 h]
    basis: paper_reading
    source: >-
      Our reading: the paper's ~6 h result (section Detumbling Maneuver) with a 50 % margin.
    rationale: >-
      From the paper's figure without margin to a 100 % margin.

  - id: A-REQ-RMS-WIN
    name: window of the 1 arcmin RMS pointing requirement
    requirement: ADCS-PNT-002
    path: params.window
    value: 15 min
    range: [1 min, 60 min]
    basis: paper_reading
    source: >-
      Our reading: the paper gives "(1 arcmin RMS)" without a window; ECSS-E-ST-60-10C leaves it to
      the requirement; we take the 15 min imaging window.
    rationale: >-
      From a one-minute exposure series to most of the imaging part of an orbit.

  - id: A-REQ-OBS-START
    name: time from which the orbits of ADCS-OBS-001 are counted
    requirement: ADCS-OBS-001
    path: params.start
    value: 30 min
    range: [15 min, 60 min]
    basis: design_choice
    source: >-
      Ours: after the acquisition slew from the detumbled state.
    rationale: >-
      From a quick acquisition to a full hour of settling.

  - id: A-REQ-OBS2-WIN
    name: continuous imaging that counts a target as served (ADCS-OBS-002)
    requirement: ADCS-OBS-002
    path: params.min_window
    value: 15 min
    range: [5 min, 15 min]
    basis: paper_reading
    source: >-
      Our reading of section Re-Pointing: each target kept for at least 15 minutes, as in the
      mission requirement's 15 min.
    rationale: >-
      The paper's goal of "multiple targets each orbit" does not repeat the 15 min; 5 min is a
      short but usable photometric series.

  - id: A-REQ-ST-SUN
    name: Sun keep-out of the star tracker (derived requirement)
    requirement: ADCS-ST-001
    path: threshold
    value: 45 deg
    range: [30 deg, 60 deg]
    basis: hardware
    source: >-
      The star tracker's assumed Sun exclusion (A-ST-SUN), made a requirement.
    rationale: >-
      As A-ST-SUN.

  - id: A-REQ-AKE-PCT
    name: percentile of the knowledge error in ADCS-AD-001
    requirement: ADCS-AD-001
    path: params.percentile
    value: 99.73
    range: [95.0, 100.0]
    basis: design_choice
    source: >-
      Ours: ECSS-E-ST-60-10C AKE at the 99.73 % (3 sigma) level of the time in TRACK.
    rationale: >-
      From a 2 sigma reading to the largest sample.

  - id: A-REQ-PNT-ACQ
    name: acquisition allowance after each target switch (pointing)
    requirement: ADCS-PNT-001
    path: params.acquisition
    value: 10 min
    range: [5 min, 30 min]
    basis: design_choice
    source: >-
      Ours: the paper gives the 1 deg bound without saying from when; 10 min covers a 180 deg slew
      at the 1 deg/s limit plus settling.
    rationale: >-
      From a slew with no settling margin to half of the time a target is observable.

  - id: A-REQ-AD-ACQ
    name: acquisition allowance after each target switch (determination)
    requirement: ADCS-AD-001
    path: params.acquisition
    value: 10 min
    range: [5 min, 30 min]
    basis: design_choice
    source: >-
      Ours, as ADCS-PNT-001 (A-REQ-PNT-ACQ).
    rationale: >-
      As A-REQ-PNT-ACQ.

  # ------------------------------------------------------------------ the life
  - id: A-LIFE-ALT
    name: lowest mean perigee altitude allowed over the two-year life
    requirement: ADCS-LIFE-001
    path: params.altitude_min
    value: 550 km
    range: [500 km, 600 km]
    basis: design_choice
    source: >-
      Ours: the paper states no altitude floor. 550 km is 55 km below the scenarios' starting mean
      perigee (605 km, README "Two-year life"). There the high-activity density (NRLMSISE-00 table,
      1.8e-12 kg/m^3, scale height 85 km) is 11 times the nominal one at the starting perigee, which
      raises the drag torque's momentum per orbit (1.6e-6 N m s at the start, README "Verification
      across the life") to that of the gravity gradient (2e-5 N m s). The epochs fly the
      nominal-activity orbit (mean perigee 601-605 km); the floor bounds how far below it a
      high-activity life may go while drag stays a minor disturbance. ADCS-LIFE-001 checks it at
      high activity (ECSS-E-ST-10-04C long-term level, F10.7 = 250 sfu, Ap = 45).
    rationale: >-
      500 km: a floor that only keeps the orbit above the fast-decay regime; 600 km: one that allows
      no decay below the starting perigee (the high-activity budget, 571.9 km after two years, fails
      it). The sensitivity profile does not vary it (it does not re-run the life's epochs); the
      altitude budget's margin in the report gives the value at which the verdict changes.
