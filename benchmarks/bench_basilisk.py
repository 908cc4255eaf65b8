"""gnbverify's closed loop against Basilisk, side by side in one run: simulated s per wall s.

Run: ``python benchmarks/bench_basilisk.py [--truth-step S] [--fsw-period S]`` (needs the
``bench`` extra, which installs Basilisk). Both sides simulate the same 200 minutes of the
paper's slew-and-track case (``scenarios/paper_track_alpha_circini.yaml``) on one core, timed
the median of ``--repeats`` (default 3) runs, the two codes alternating so that both see the
same load; wall and CPU seconds.

* gnbverify: ``build_case`` + ``run_case`` of the scenario, every truth model on (J2, drag,
  SRP, Moon; gravity-gradient, drag, SRP and residual-dipole torques, magnetorquers), six sun
  sensors, magnetometer, star tracker with its sky index, TRIAD/QUEST, rate filter, mode logic,
  Lyapunov control and momentum dumping at the flight-software period, logged every second.
  Timed twice: at Basilisk's steps (0.1 s truth in every mode, 1 s flight software: the
  equal-step comparison) and at ``--truth-step`` / ``--fsw-period`` (default: the scenario
  schema's default steps, i.e. what ``gnbverify run`` uses: 0.5 s, 0.1 s while detumbling).
  Once more at Basilisk's steps with the truth models cut to Basilisk's (:data:`BSK_MODELS`: no
  SRP force or torque, no Moon, no residual-dipole torque; J2, drag and the gravity-gradient and
  drag torques kept), the like-for-like truth; the sensors, estimation, magnetorquers and the
  geomagnetic field they need still run.
* Basilisk: ``Spacecraft`` (GNB mass and inertia) with three ``BalancedWheels`` reaction wheels,
  ``GravityGradientEffector``, Earth point mass + J2 (degree-2 spherical harmonics), drag
  (``ExponentialAtmosphere`` + ``FacetDragDynamicEffector`` on the six faces), RK4 at 0.1 s;
  flight software at 1 Hz: ``simpleNav`` (perfect navigation), ``inertial3D`` holding the
  attitude gnbverify's software tracks, ``attTrackingError``, ``mrpFeedback``,
  ``rwMotorTorque``; spacecraft state and guidance recorded every second. Not on the Basilisk
  side (they would need SPICE ephemerides or more modules): SRP, the Moon, the geomagnetic
  field and magnetorquers, sensors and estimation. So Basilisk does less work per step, and
  the ratio is conservative for gnbverify.

The wall time excludes building (printed separately): Python set-up and
``InitializeSimulation`` for Basilisk, ``build_case`` (catalogue index, noise draws) for
gnbverify.
"""

from __future__ import annotations

import argparse
import os
import platform
import time
from pathlib import Path

import numpy as np
from Basilisk.architecture import messaging
from Basilisk.fswAlgorithms import attTrackingError, inertial3D, mrpFeedback, rwMotorTorque
from Basilisk.simulation import (
    GravityGradientEffector,
    exponentialAtmosphere,
    facetDragDynamicEffector,
    gravityEffector,
    reactionWheelStateEffector,
    simpleNav,
    spacecraft,
)
from Basilisk.utilities import SimulationBaseClass, macros, simIncludeRW

from gnbverify.config.scenario import StepsCfg, load_scenario_file
from gnbverify.constants import J2_EARTH, MU_EARTH, R_EARTH
from gnbverify.simulation.build import build_case, initial_orbit
from gnbverify.simulation.run import run_case

ROOT = Path(__file__).resolve().parents[1]
SCENARIO = ROOT / "scenarios" / "paper_track_alpha_circini.yaml"
BSK_TRUTH_STEP = 0.1
BSK_FSW_PERIOD = 1.0
BSK_MODELS = {"srp": False, "moon": False, "srp_torque": False, "magnetic_torque": False}
"""The truth models Basilisk's side has no counterpart for (``models:`` switched off for the like-for-like run)."""
# Vallado table 8-4 band 600-700 km: the exponential model's base density and scale height,
# referred to the surface for Basilisk's single-exponential model
RHO_600KM = 1.454e-13
H_600KM = 71.835e3


def _mrp(q: np.ndarray) -> list[float]:
    """Basilisk's sigma_BN of a scalar-last quaternion (A(q) = [BN]), the short set."""
    q = q if q[3] >= 0 else -q
    return (q[:3] / (1.0 + q[3])).tolist()


def build_basilisk(case, duration: float, dt: float, fsw_period: float):
    """The comparable Basilisk simulation (module docstring); returns the simulation object."""
    sc_model = case.spacecraft
    sim = SimulationBaseClass.SimBaseClass()
    proc = sim.CreateNewProcess("process")
    proc.addTask(sim.CreateNewTask("dynamics", macros.sec2nano(dt)), 100)
    proc.addTask(sim.CreateNewTask("fsw", macros.sec2nano(fsw_period)), 50)

    sc = spacecraft.Spacecraft()
    sc.ModelTag = "gnb"
    sc.hub.mHub = sc_model.mass
    sc.hub.IHubPntBc_B = np.asarray(sc_model.inertia_body).tolist()
    r0, v0 = initial_orbit(case.scenario)
    sc.hub.r_CN_NInit = r0.tolist()
    sc.hub.v_CN_NInit = v0.tolist()
    sc.hub.sigma_BNInit = _mrp(np.asarray(case.scenario.initial.quaternion, dtype=float))
    sc.hub.omega_BN_BInit = list(case.scenario.initial.rate)

    earth = gravityEffector.GravBodyData()
    earth.planetName = "earth"
    earth.mu = MU_EARTH
    earth.radEquator = R_EARTH
    earth.isCentralBody = True
    field = gravityEffector.SphericalHarmonicsGravityModel()
    field.muBody, field.radEquator, field.maxDeg = MU_EARTH, R_EARTH, 2
    field.cBar = [[1.0], [0.0, 0.0], [-J2_EARTH / np.sqrt(5.0), 0.0, 0.0]]
    field.sBar = [[0.0], [0.0, 0.0], [0.0, 0.0, 0.0]]
    earth.gravityModel = field
    sc.gravField.gravBodies = spacecraft.GravBodyVector([earth])

    factory = simIncludeRW.rwFactory()
    wheels = sc_model.wheels
    for k in range(wheels.count):
        factory.create("custom", wheels.axes_body[:, k].tolist(), Js=wheels.inertia, u_max=wheels.torque_max,
                       RWModel=messaging.BalancedWheels)
    rw = reactionWheelStateEffector.ReactionWheelStateEffector()
    if hasattr(rw, "includeWheelMassProperties"):  # later versions can; 2.12's hub holds the rotors
        rw.includeWheelMassProperties = False
    factory.addToSpacecraft("wheels", rw, sc)

    gg = GravityGradientEffector.GravityGradientEffector()
    gg.ModelTag = "gravityGradient"
    gg.addPlanetName(earth.planetName)
    sc.addDynamicEffector(gg)

    atmo = exponentialAtmosphere.ExponentialAtmosphere()
    atmo.ModelTag = "atmosphere"
    atmo.planetRadius = R_EARTH
    atmo.scaleHeight = H_600KM
    atmo.baseDensity = RHO_600KM * np.exp(600e3 / H_600KM)
    atmo.addSpacecraftToModel(sc.scStateOutMsg)
    drag = facetDragDynamicEffector.FacetDragDynamicEffector()
    drag.ModelTag = "drag"
    for area, normal, cp in zip(sc_model.face_areas, sc_model.face_normals_body, sc_model.face_cp_body):
        drag.addFacet(float(area), float(sc_model.drag_coefficient), normal.tolist(), cp.tolist())
    drag.atmoDensInMsg.subscribeTo(atmo.envOutMsgs[0])
    sc.addDynamicEffector(drag)

    for model, prio in ((rw, 300), (atmo, 200), (sc, 100), (gg, 90), (drag, 90)):
        sim.AddModelToTask("dynamics", model, prio)

    nav = simpleNav.SimpleNav()
    nav.ModelTag = "nav"
    nav.scStateInMsg.subscribeTo(sc.scStateOutMsg)
    ref = inertial3D.inertial3D()
    ref.ModelTag = "reference"
    ref.sigma_R0N = _mrp(np.asarray(case.fsw.q_desired[0], dtype=float))
    err = attTrackingError.attTrackingError()
    err.ModelTag = "error"
    err.attNavInMsg.subscribeTo(nav.attOutMsg)
    err.attRefInMsg.subscribeTo(ref.attRefOutMsg)
    vehicle = messaging.VehicleConfigMsgPayload()
    vehicle.ISCPntB_B = np.asarray(sc_model.inertia_body).ravel().tolist()
    vehicle_msg = messaging.VehicleConfigMsg().write(vehicle)
    rw_params = factory.getConfigMessage()
    control = mrpFeedback.mrpFeedback()
    control.ModelTag = "control"
    # PD on the MRP error: J theta'' = -K theta / 4 - P theta', natural frequency 0.03 rad/s,
    # damping 0.9 with the GNB's ~0.048 kg m^2
    j = float(np.max(np.diag(sc_model.inertia_body)))
    control.K = 4.0 * j * 0.03**2
    control.P = 2.0 * 0.9 * j * 0.03
    control.Ki = -1.0
    control.guidInMsg.subscribeTo(err.attGuidOutMsg)
    control.vehConfigInMsg.subscribeTo(vehicle_msg)
    control.rwParamsInMsg.subscribeTo(rw_params)
    control.rwSpeedsInMsg.subscribeTo(rw.rwSpeedOutMsg)
    mapping = rwMotorTorque.rwMotorTorque()
    mapping.ModelTag = "wheelMapping"
    mapping.controlAxes_B = [1, 0, 0, 0, 1, 0, 0, 0, 1]
    mapping.rwParamsInMsg.subscribeTo(rw_params)
    mapping.vehControlInMsg.subscribeTo(control.cmdTorqueOutMsg)
    rw.rwMotorCmdInMsg.subscribeTo(mapping.rwMotorTorqueOutMsg)
    for model, prio in ((nav, 50), (ref, 40), (err, 30), (control, 20), (mapping, 10)):
        sim.AddModelToTask("fsw", model, prio)

    recorders = (sc.scStateOutMsg.recorder(macros.sec2nano(1.0)), err.attGuidOutMsg.recorder(macros.sec2nano(1.0)))
    for rec in recorders:
        sim.AddModelToTask("fsw", rec, 0)
    sim.InitializeSimulation()
    sim.ConfigureStopTime(macros.sec2nano(duration))
    sim.keep = (vehicle_msg, rw_params, factory, earth, field, recorders)  # keep the messages alive
    return sim


def _steps(scenario, truth: float, fsw_period: float, by_mode: dict):
    log = max(scenario.steps.log, fsw_period)
    log = fsw_period * max(1, round(log / fsw_period))
    steps = StepsCfg(truth=f"{truth} s", truth_by_mode={m: f"{h} s" for m, h in by_mode.items()},
                     flight_software=f"{fsw_period} s", log=f"{log} s")
    return scenario.model_copy(update={"steps": steps})


def _timed(function) -> tuple[float, float]:
    """(wall, CPU) seconds of one call."""
    w, c = time.perf_counter(), time.process_time()
    function()
    return time.perf_counter() - w, time.process_time() - c


def main() -> None:
    default = StepsCfg()
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--truth-step", type=float, default=None,
                    help=f"gnbverify truth step [s] in every mode (default: the default steps, {default.truth} s and "
                         + ", ".join(f"{m} {h} s" for m, h in default.truth_by_mode.items()) + ")")
    ap.add_argument("--fsw-period", type=float, default=default.flight_software,
                    help=f"gnbverify flight-software period [s] (default {default.flight_software})")
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args()

    base = load_scenario_file(SCENARIO)[0]
    variants = {"gnbverify, equal steps": (BSK_TRUTH_STEP, BSK_FSW_PERIOD, {}),
                "gnbverify, equal steps and truth": (BSK_TRUTH_STEP, BSK_FSW_PERIOD, {})}
    if args.truth_step is None:
        variants["gnbverify, default steps"] = (default.truth, args.fsw_period, dict(default.truth_by_mode))
    else:
        variants["gnbverify, chosen steps"] = (args.truth_step, args.fsw_period, {})
    scenarios = {name: _steps(base, *st) for name, st in variants.items()}
    scenarios["gnbverify, equal steps and truth"] = scenarios["gnbverify, equal steps and truth"].model_copy(
        update={"models": base.models.model_copy(update=BSK_MODELS)})
    duration = base.duration
    print(f"{base.id}: {duration:.0f} s simulated; {platform.processor() or platform.machine()}, "
          f"{os.cpu_count()} CPUs, load average at start {os.getloadavg()[0]:.2f}")
    for s in scenarios.values():
        run_case(build_case(s, 0))  # compile / load numba's cache

    times: dict[str, list] = {name: [] for name in ["basilisk", *scenarios]}
    for _ in range(args.repeats):
        holder = {}
        build = _timed(lambda: holder.update(sim=build_basilisk(build_case(base, 0), duration, BSK_TRUTH_STEP,
                                                                 BSK_FSW_PERIOD)))
        times["basilisk"].append((build, _timed(holder["sim"].ExecuteSimulation)))
        for name, s in scenarios.items():
            build = _timed(lambda: holder.update(case=build_case(s, 0)))
            times[name].append((build, _timed(lambda: run_case(holder["case"]))))

    steps = {"basilisk": (BSK_TRUTH_STEP, BSK_FSW_PERIOD), **{k: v[:2] for k, v in variants.items()}}
    med = {name: np.median(np.array([[b[0], r[0], r[1]] for b, r in t]), axis=0) for name, t in times.items()}
    rate_bsk, cpu_bsk = duration / med["basilisk"][1], med["basilisk"][2]
    print(f"medians of {args.repeats}, one core ('x Basilisk': wall-time ratio; 'CPU x': CPU-time ratio):")
    print(f"{'':<34} {'truth s':>8} {'fsw s':>6} {'build s':>8} {'run s':>7} {'run CPU s':>9} {'sim s / wall s':>15} "
          f"{'x Basilisk':>11} {'CPU x':>6}")
    for name, (b, r, c) in med.items():
        rate = duration / r
        truth = f"{steps[name][0]:g}" + ("*" if variants.get(name, (0, 0, {}))[2] else "")
        print(f"{name:<34} {truth:>8} {steps[name][1]:>6.3g} {b:>8.2f} {r:>7.2f} {c:>9.2f} {rate:>15,.0f} "
              f"{rate / rate_bsk:>11.1f} {cpu_bsk / c:>6.1f}")
    if any(v[2] for v in variants.values()):
        print("* and " + ", ".join(f"{m} {h:g} s" for m, h in default.truth_by_mode.items()) + " (steps.truth_by_mode)")
    print(f"load average at end {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
