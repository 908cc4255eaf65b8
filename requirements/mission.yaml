# Mission requirements of the seed paper (section "Mission Requirements"), one entry each, as
# checks over simulated scenario sweeps. Thresholds are the paper's; where the paper gives no
# number (detumbling time, "absorbable" momentum) the rationale states how it was derived.
# probability = fraction of cases the metric must meet the threshold in (containment);
# confidence = statistical confidence the Monte Carlo sample must show it with.
requirements:
  - id: ADCS-OBS-001
    text: The ADCS shall allow imaging of a target field for 15 minutes continuously for each orbit.
    level: shall
    source: seed paper, Mission Requirements, item 1
    method: analysis
    rationale: >-
      Imaging needs the target observable (clear of the Earth limb + 100 km and of the camera's
      Sun exclusion), the boresight within the 1 deg pointing requirement and the attitude known
      from the star tracker (the only sensor that meets the pointing knowledge needed). Orbits are
      counted from 30 min, after the acquisition slew from the detumbled state; in every complete
      orbit after that a window of at least 15 min must start. A window counts wholly for the
      orbit it starts in (it is not cut at the orbit's end: the imaging geometry repeats each
      orbit, so cutting would fail a 24 min window that happens to straddle the boundary).
    check: continuous_window
    params: {pointing_bound: 1 deg, start: 30 min}
    threshold: 15 min
    scenarios: [pointing_mc]
    criterion: {probability: 0.9973, confidence: 0.90}

  - id: ADCS-OBS-002
    text: The ADCS should accommodate observations of multiple targets in a single orbit.
    level: should
    source: seed paper, Mission Requirements, items 1 (goal) and 2; section Re-Pointing
    method: analysis
    rationale: >-
      Section Re-Pointing reads "multiple targets each orbit" as pointing at more than one star per
      orbit and keeping each for at least 15 minutes: at least 2 targets per orbit, each imaged
      continuously (as in ADCS-OBS-001: in a window that starts in the orbit) for 15 min. The
      scenario's slots are planned for each case's geometry (schedule: planned, gnbverify.planning;
      its orbits counted from the same 30 min), so the verdict says what a planner achieves over
      the mission's geometries, not what one hand-made schedule does in one.
    check: targets_per_orbit
    params: {pointing_bound: 1 deg, min_window: 15 min, start: 30 min}
    threshold: "2"
    scenarios: [multi_target_mc]

  - id: ADCS-PNT-001
    text: The ADCS shall provide a pointing accuracy less than 1 deg on each target.
    level: shall
    source: seed paper, Mission Requirements, item 3
    method: analysis
    rationale: >-
      ECSS-E-ST-60-10C absolute performance error (APE): the true angle between the camera
      boresight and the scheduled target, its largest value at any tick over the scheduled time:
      every target slot from its start plus a 10 min acquisition allowance to its end, whatever
      mode the flight software is in (a reading over TRACK alone would drop the samples the
      software itself judged off target; the report shows it beside). The allowance: a slew of
      up to 180 deg at the 0.8 deg/s slew-rate limit takes 3.75 min, the rest covers the rate
      build-up, the settling under the 0.5 deg TRACK entry angle and its hold.
    check: pointing_error
    params: {statistic: max, during: scheduled, acquisition: 10 min}
    threshold: 1 deg
    scenarios: [pointing_mc, multi_target_mc]
    criterion: {probability: 0.9973, confidence: 0.90}

  - id: ADCS-PNT-002
    text: The ADCS shall provide a pointing accuracy of 1 arcmin RMS on each target.
    level: shall
    source: seed paper, Mission Requirements, item 3 (the parenthesis "1 arcmin RMS")
    method: analysis
    rationale: >-
      The paper puts "(1 arcmin RMS)" beside the 1 deg figure without a window; ECSS-E-ST-60-10C
      leaves the RMS window open, so it is taken as the 15 min imaging window of ADCS-OBS-001
      (sliding over the scheduled time of ADCS-PNT-001; the worst window counts).
    check: pointing_error
    params: {statistic: rms, window: 15 min, during: scheduled, acquisition: 10 min}
    threshold: 1 arcmin
    scenarios: [pointing_mc, multi_target_mc]
    criterion: {probability: 0.9973, confidence: 0.90}

  - id: ADCS-AD-001
    text: The attitude determination error shall be less than 10 arcsec.
    level: shall
    source: seed paper, Mission Requirements, item 4
    method: analysis
    rationale: >-
      ECSS-E-ST-60-10C absolute knowledge error (AKE) of the full attitude (total rotation angle
      between true and estimated attitude), 99.73rd percentile over the scheduled time of
      ADCS-PNT-001 (10 min acquisition allowance).
    check: knowledge_error
    params: {component: total, statistic: percentile, percentile: 99.73, during: scheduled, acquisition: 10 min}
    threshold: 10 arcsec
    scenarios: [pointing_mc]
    criterion: {probability: 0.9973, confidence: 0.90}

  - id: ADCS-AD-002
    text: With the star tracker, the knowledge of the camera boresight direction shall be better than 10 arcsec.
    level: shall
    source: seed paper, Mission Requirements, item 4 (read for the camera line of sight and the star tracker only)
    method: analysis
    rationale: >-
      The most lenient reading of item 4: only the camera's line-of-sight (cross-boresight) part
      of the AKE, only while the attitude comes from the star tracker (QUEST), 99.73rd percentile
      over that part of the scheduled time of ADCS-PNT-001.
    check: knowledge_error
    params: {component: cross_boresight, statistic: percentile, percentile: 99.73, during: scheduled,
             acquisition: 10 min, sources: [QUEST]}
    threshold: 10 arcsec
    scenarios: [pointing_mc]
    criterion: {probability: 0.9973, confidence: 0.90}

  - id: ADCS-DET-001
    text: >-
      The ADCS shall detumble the spacecraft from rates up to 60 deg/s to a body angular momentum
      the reaction wheels can absorb (at most 3 mNms) within 9 hours.
    level: shall
    source: seed paper, section Detumbling Maneuver (60 deg/s design case, ~6 h result)
    method: analysis
    rationale: >-
      Absorbable momentum: 10 % of one wheel's 30 mNms capacity (3 mNms, about 3.6 deg/s for the
      GNB), leaving 90 % of every wheel for the acquisition slew and the disturbance momentum
      stored between desaturations. Time: the paper's ~6 h with a 50 % margin (9 h), the usual
      margin on a simulated preliminary-design performance figure.
    check: detumble_time
    params: {momentum_max: 3 mNms}
    threshold: 9 h
    scenarios: [detumble_mc]
    criterion: {probability: 0.95, confidence: 0.95}

  - id: ADCS-LIFE-001
    text: The ADCS shall be capable of operating for the full duration of the mission (2 years).
    level: shall
    source: seed paper, Mission Requirements, item 5
    method: analysis
    rationale: >-
      Two years of attitude at 0.1 s cannot be simulated, nor need they be: the imaging, pointing
      and determination requirements (ADCS-OBS-001/-002, ADCS-PNT-001/-002, ADCS-AD-001/-002) are
      re-verified at epochs along the life, each started from the long-term propagated orbit (mean
      elements: J2, drag at nominal activity, Sun, Moon; the paper's orbit is not exactly
      Sun-synchronous, so its node drifts 0.75-1 h of local time a year and the beta angle and
      eclipses with it) and that date's Sun, Moon and field. Epochs: every 3 months in the quick
      profile, monthly in the full one, plus the days of extreme beta angle and longest eclipse.
      Each epoch runs 1 case per scenario (quick) or 8 (full, the scenarios' quick count: 852 per
      scenario and epoch, the count a 99.73 %/90 % PASS needs, would be ~46 000 cases), with each
      requirement judged by its own criterion there. An epoch passes when none of them FAILS or
      errs there and the momentum budget holds (the secular disturbance momentum per orbit at the
      tracking attitude no more than the torquers' removal capacity at 0.12 A m^2 across that
      epoch's field, and one orbit's load within a wheel's 30 mNms). The metric is the verified
      life, the mission time of the last epoch before the first failing one, cut where the mean
      perigee falls below 550 km at high solar activity (A-LIFE-ALT). The margin per epoch is the
      worst child's margin divided by its threshold (dimensionless: the children's units differ).
    check: lifetime
    params:
      requirements: [ADCS-OBS-001, ADCS-OBS-002, ADCS-PNT-001, ADCS-PNT-002, ADCS-AD-001, ADCS-AD-002]
      step_quick: 3 month
      step_full: 1 month
      extremes: true
      cases_quick: 1
      cases_full: 8
      activity: nominal
      altitude_min: 550 km
      altitude_activity: high
    threshold: 2 year
    scenarios: [pointing_mc, multi_target_mc]
