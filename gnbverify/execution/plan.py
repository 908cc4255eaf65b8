"""Expansion of a scenario's sweep into cases, with deterministic per-case seeds.

Case ``index`` of a scenario is grid point ``g`` and Monte Carlo draw ``k``, with
``index = g * N + k`` (``N`` Monte Carlo cases in the profile, 1 without a Monte Carlo). The
draws and the simulation seed of draw ``k`` come from ``SeedSequence(scenario_seed,
spawn_key=(k,))`` alone (``spawn(...)[k]`` of the scenario seed), so a case re-run on its own
gives identical numbers, the quick profile's cases are the first cases of the full profile, and
every grid point sees the same draws (common random numbers).
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass, field

import numpy as np

from pydantic import ValidationError

from ..config.errors import ConfigError, line_of
from ..config.scenario import Scenario
from ..config.sweep import EPOCH_KIND, INERTIA_PATH, Dispersion, dispersion_grid_path, resolve_path
from .scenarios import ScenarioSource, apply_values, value_at


@dataclass(frozen=True)
class CaseSpec:
    """One case: where it comes from and the values it was given."""

    scenario_id: str
    index: int
    grid_point: int
    mc_index: int
    seed: int
    """The seed passed to :func:`gnbverify.simulation.simulate` (noise, biases)."""
    scenario_seed: int
    grid_values: dict[str, object]
    """Grid values as written in YAML."""
    drawn: dict[str, object]
    """Monte Carlo draws (SI; vectors as tuples)."""
    variant: str = ""
    """The sensitivity variant the case belongs to (``A-ST-FOV:low``, ``nominal``); empty in other runs."""
    overrides: dict[str, object] = field(default_factory=dict)
    """Values the variant set in the scenario before the draws (SI; a choice as written)."""

    @property
    def case_id(self) -> str:
        return f"{self.scenario_id}/{self.index}"

    @property
    def group(self) -> str:
        return f"{self.scenario_id}/g{self.grid_point}"


def draw_streams(scenario_seed: int, mc_index: int) -> tuple[np.random.Generator, int]:
    """(generator for the draws, simulation seed) of Monte Carlo draw ``mc_index``."""
    ss = np.random.SeedSequence(scenario_seed, spawn_key=(mc_index,))
    draws, sim = ss.spawn(2)
    return np.random.default_rng(draws), int(sim.generate_state(1, np.uint64)[0])


def dispersed_inertia(nominal: np.ndarray, moment_scale: np.ndarray, rotation_vector: np.ndarray) -> np.ndarray:
    """``R V diag(lambda * moment_scale) V^T R^T``: the nominal inertia with its principal moments
    (ascending, ``numpy.linalg.eigh``) scaled and its principal axes turned by the rotation
    ``R = exp([phi x])`` (``phi`` the rotation vector in body axes; scipy's ``Rotation``), the
    similarity transform of an inertia tensor (M&C eq. 3.140)."""
    from scipy.spatial.transform import Rotation

    j = np.asarray(nominal, float)
    lam, v = np.linalg.eigh(0.5 * (j + j.T))
    r = Rotation.from_rotvec(np.asarray(rotation_vector, float)).as_matrix() @ v
    out = r @ np.diag(lam * np.asarray(moment_scale, float)) @ r.T
    return 0.5 * (out + out.T)


def draw(d: Dispersion, nominal: object, rng: np.random.Generator) -> object:
    """One draw of dispersion ``d`` around the scenario's ``nominal`` value (SI)."""
    shape = np.shape(nominal)
    nom = np.asarray(nominal, float)
    if d.distribution == "inertia":
        scale = 1.0 + d.moment_sigma * rng.standard_normal(3)
        phi = d.axis_sigma * rng.standard_normal(3)
        return tuple(tuple(float(x) for x in row) for row in dispersed_inertia(nom, scale, phi))
    if d.distribution == "uniform_on_sphere":
        u = rng.standard_normal(3)
        u /= np.linalg.norm(u)
        return tuple(float(x) for x in rng.uniform(*d.magnitude) * u)
    if d.distribution == "uniform_rotation":
        q = rng.standard_normal(4)
        return tuple(float(x) for x in q / np.linalg.norm(q))
    if d.distribution == "normal":
        mean = nom if d.mean is None else np.full(shape, d.mean)
        x = mean + d.sigma * rng.standard_normal(shape)
    else:
        lo, hi = (d.low, d.high) if d.half_width is None else (nom - d.half_width, nom + d.half_width)
        x = rng.uniform(lo, hi, shape)
    if d.clip is not None:
        x = np.clip(x, -np.inf if d.clip[0] is None else d.clip[0], np.inf if d.clip[1] is None else d.clip[1])
    if resolve_path(d.path).kind == EPOCH_KIND:
        x = np.round(x)  # whole seconds: the date written into the case's YAML is then exact
    return float(x) if shape == () else tuple(float(v) for v in np.ravel(x))


def grid_points(scenario: Scenario) -> list[dict[str, object]]:
    """The cartesian product of the scenario's grid (one empty point without a grid)."""
    grid = scenario.sweep.grid if scenario.sweep is not None else {}
    return [dict(zip(grid, values)) for values in itertools.product(*grid.values())]


def mc_cases(scenario: Scenario, profile: str) -> int:
    """Monte Carlo cases per grid point in ``profile`` (1 without a Monte Carlo)."""
    mc = scenario.sweep.monte_carlo if scenario.sweep is not None else None
    return 1 if mc is None else mc.cases[profile]


def case_count(scenario: Scenario, profile: str) -> int:
    """Cases of the scenario in ``profile``."""
    return len(grid_points(scenario)) * mc_cases(scenario, profile)


def dispersions_at(source: ScenarioSource, grid_values: dict[str, object]) -> tuple[Dispersion, ...]:
    """The Monte Carlo dispersions at a grid point: a grid over ``sweep.monte_carlo.dispersions.J.PARAM``
    replaces that parameter of dispersion J (validated as written in YAML; raises :class:`ConfigError`
    on the grid path when the result is not a valid dispersion)."""
    mc = source.scenario.sweep.monte_carlo if source.scenario.sweep is not None else None
    if mc is None:
        return ()
    changed: dict[int, dict[str, object]] = {}
    for path, value in grid_values.items():
        at = dispersion_grid_path(path)
        if at is not None:
            changed.setdefault(at[0], {})[at[1]] = value
    out = list(mc.dispersions)
    for j, params in changed.items():
        raw = dict(source.raw["sweep"]["monte_carlo"]["dispersions"][j], **params)
        try:
            out[j] = Dispersion.model_validate(raw)
        except ValidationError as exc:
            msg = "; ".join(e["msg"].removeprefix("Value error, ") for e in exc.errors())
            raise ConfigError(msg, file=source.file, item_id=source.id,
                              field=f"sweep.monte_carlo.dispersions.{j}.{next(iter(params))}") from None
    return tuple(out)


def case_spec(source: ScenarioSource, index: int, profile: str, seed: int | None = None) -> CaseSpec:
    """The spec of case ``index`` of ``source`` in ``profile``: grid point, draws and seeds.

    ``seed`` replaces the scenario's seed (``--seed``).
    """
    sc = source.scenario
    n = case_count(sc, profile)
    if not 0 <= index < n:
        raise ConfigError(f"case index {index} is out of range: the scenario has {n} cases in profile '{profile}'",
                          file=source.file, item_id=sc.id, field="sweep")
    per = mc_cases(sc, profile)
    g, k = divmod(index, per)
    scenario_seed = (sc.sweep.seed if sc.sweep is not None else 0) if seed is None else seed
    rng, sim_seed = draw_streams(scenario_seed, k)
    grid = grid_points(sc)[g]
    try:
        dispersions = dispersions_at(source, grid)
    except ConfigError as exc:
        raise _case_error(exc, source, index, g, k, grid) from None
    drawn = {}
    for j, d in enumerate(dispersions):
        nominal = value_at(sc, d.path)
        if nominal is None:  # a mapping's key the scenario does not list (steps.truth_by_mode.track)
            if (d.distribution == "normal" and d.mean is None) or d.half_width is not None:
                raise ConfigError(f"dispersion of '{d.path}': the scenario does not set it, so there is no nominal "
                                  "value to draw about; give the dispersion a mean (normal) or low and high (uniform)",
                                  file=source.file, line=line_of(source.node, source.loc + ("sweep", "monte_carlo",
                                                                                           "dispersions", j)),
                                  item_id=sc.id, field=f"sweep.monte_carlo.dispersions.{j}")
            nominal = float("nan")  # a scalar field: the draw takes only its shape
        drawn[d.path] = draw(d, nominal, rng)
    return CaseSpec(sc.id, index, g, k, sim_seed, scenario_seed, grid, drawn, source.variant,
                    dict(source.overrides))


def _onboard_pins(source: ScenarioSource, spec: CaseSpec) -> dict[str, object]:
    """Values the flight software keeps at the nominal while the truth is dispersed: a Monte Carlo
    of the inertia leaves the onboard inertia at the scenario's (unless the scenario gives its own)."""
    sc = source.scenario
    if INERTIA_PATH in spec.drawn and sc.flight_software.inertia_kg_m2 is None:
        return {"flight_software.inertia_kg_m2": [list(map(float, row)) for row in sc.spacecraft.inertia_kg_m2]}
    return {}


def case_scenario(source: ScenarioSource, spec: CaseSpec) -> Scenario:
    """The case's scenario: the source with the case's values written in, validated again
    (raises :class:`ConfigError` naming the file, the line of the grid value or dispersion behind
    it, the id and the field if the values make it invalid). A dispersed inertia is the truth's
    only: the onboard inertia stays nominal (:func:`_onboard_pins`)."""
    try:
        return apply_values(source, spec.drawn, {**spec.grid_values, **_onboard_pins(source, spec)})
    except ConfigError as exc:
        raise _case_error(exc, source, spec.index, spec.grid_point, spec.mc_index, spec.grid_values) from None


def make_case(source: ScenarioSource, index: int, profile: str, seed: int | None = None) -> tuple[CaseSpec, Scenario]:
    """Case ``index`` of ``source`` in ``profile``: its spec and its scenario (validated).

    ``seed`` replaces the scenario's seed (``--seed``).
    """
    spec = case_spec(source, index, profile, seed)
    return spec, case_scenario(source, spec)


def _covers(path: str, field: str | None) -> bool:
    """Whether an error on ``field`` is about the value a sweep wrote at ``path``."""
    return field is not None and (field == path or field.startswith(path + ".") or path.startswith(field + "."))


def _case_error(exc: ConfigError, source: ScenarioSource, index: int, g: int, k: int,
                grid: dict[str, object]) -> ConfigError:
    """The errors of an invalid case, each at the line of the grid value or dispersion behind it
    (worded without the case index, so the same bad value in many cases is reported once)."""
    sweep = source.scenario.sweep
    sizes = [len(v) for v in sweep.grid.values()] if sweep is not None else []
    at = dict(zip(sweep.grid, np.unravel_index(g, sizes))) if sizes else {}
    dispersions = sweep.monte_carlo.dispersions if sweep is not None and sweep.monte_carlo is not None else ()
    out = []
    for e in exc.errors:
        grid_path = next((p for p in grid if _covers(p, e.field)), None)
        disp = next((j for j, d in enumerate(dispersions) if _covers(d.path, e.field)), None)
        if grid_path is not None:
            j = int(at[grid_path])
            loc = source.loc + ("sweep", "grid", grid_path, j)
            msg = f"grid value {j} of {grid_path} ({grid[grid_path]!r}): {e.message}"
        elif disp is not None:
            loc = source.loc + ("sweep", "monte_carlo", "dispersions", disp)
            msg = f"Monte Carlo draw {k} of {dispersions[disp].path}: {e.message}"
        else:
            loc = None
            msg = f"case {index} (grid point {g}, draw {k}): {e.message}"
        line = line_of(source.node, loc) if loc is not None else e.line
        out.append(ConfigError(msg, file=e.file, line=line, item_id=e.item_id, field=e.field))
    return ConfigError.combine(out)


def expected_parameters(spec: CaseSpec, scenario: Scenario) -> dict[str, object]:
    """Every real-valued parameter the case set (draws, numeric grid values and a sensitivity
    variant's values, unless a draw replaced them), as the model must have built it (SI, from the
    case's validated scenario)."""
    def numeric(p: str) -> bool:
        return resolve_path(p).real or resolve_path(p).kind == EPOCH_KIND

    paths = list(spec.drawn) + [p for p in spec.grid_values if not p.startswith("sweep.") and numeric(p)]
    paths += [p for p in spec.overrides if numeric(p) and not any(_covers(p, d) for d in paths)]
    return {p: value_at(scenario, p) for p in paths}


def expand(source: ScenarioSource, profile: str, seed: int | None = None) -> list[tuple[CaseSpec, Scenario]]:
    """Every case of ``source`` in ``profile``."""
    return [make_case(source, i, profile, seed) for i in range(case_count(source.scenario, profile))]
