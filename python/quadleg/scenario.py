"""A map scenario (TOML, docs/map.md) and the grid it spans, expanded exactly as
`quadleg map` expands it: the same float expressions in the same order, so every
point's values are the same doubles on both sides (a test compares them with the
binary's `--plan`)."""

import math
import tomllib
from dataclasses import dataclass
from pathlib import Path
from typing import NamedTuple

MAX_POINTS = 1_000_000
# FMU parameters a scenario may not set: the grid's own axes, and the settings of
# the other plant modes, which a map does not use.
RESERVED = {"controller", "plant", "mass_uncertainty", "deviation", "leg", "telemetry", "shm_timeout", "shm_spin", "max_step_ticks"}
KEYS = {"controllers", "mass_uncertainty", "deviation_mm", "directions", "params", "fixed", "boundary"}
BOUNDARY = {"factor": 2.0, "resolution": 0.001, "nominal_deviation_mm": [20.0, 4.0, -12.0]}
MIN_RESOLUTION = 1e-9


class ScenarioError(ValueError):
    """A scenario that cannot be run; the message names the key, in backticks."""


class Point(NamedTuple):
    index: int
    controller: str
    params: tuple  # ((name, value), ...) in the scenario's sorted key order
    direction: tuple  # the unit direction
    deviation_mm: float
    deviation_m: tuple  # as the FMU's deviation[1..3] takes it
    mass_uncertainty: float

    @property
    def deviation_components_mm(self):
        return tuple(self.deviation_mm * u for u in self.direction)


@dataclass(frozen=True)
class Param:
    name: str
    elements: tuple  # the FMU parameters it sets
    values: tuple


@dataclass(frozen=True)
class Scenario:
    controllers: tuple
    params: tuple  # Param, sorted by name
    directions: tuple  # unit vectors
    deviation_mm: tuple
    mass_uncertainty: tuple
    fixed: tuple  # ((FMU parameter, value), ...)
    boundary: tuple  # (factor, resolution, nominal_deviation_mm): quadleg map's, read to refuse what it refuses

    @property
    def shape(self):
        """Points per dimension, outermost first."""
        return (len(self.controllers), *(len(p.values) for p in self.params), len(self.directions), len(self.deviation_mm), len(self.mass_uncertainty))

    def __len__(self):
        return math.prod(self.shape)

    def point(self, index):
        """The grid point at `index` (mass uncertainty innermost, controller outermost)."""
        at, rest = [], index
        for n in reversed(self.shape):
            rest, i = divmod(rest, n)
            at.append(i)
        c, *p, d, m, u = reversed(at)
        direction, magnitude = self.directions[d], self.deviation_mm[m]
        return Point(
            index=index,
            controller=self.controllers[c],
            params=tuple((param.name, param.values[i]) for param, i in zip(self.params, p)),
            direction=direction,
            deviation_mm=magnitude,
            deviation_m=tuple((magnitude * x) * 1e-3 for x in direction),
            mass_uncertainty=self.mass_uncertainty[u],
        )

    def points(self, start=0, stop=None):
        return (self.point(i) for i in range(start, len(self) if stop is None else stop))


def load(scenario, model):
    """A Scenario from a TOML file's path or an already parsed dict, checked
    against the FMU's `model` (quadleg.model.Model)."""
    if isinstance(scenario, dict):
        return _scenario(scenario, model)
    try:
        with open(scenario, "rb") as f:
            return _scenario(tomllib.load(f), model)
    except (ScenarioError, tomllib.TOMLDecodeError) as e:
        raise ScenarioError(f"{Path(scenario)}: {e}") from None


def _scenario(spec, model):
    for key in spec:
        if key not in KEYS:
            raise ScenarioError(f"`{key}`: unknown key, expected one of {', '.join(f'`{k}`' for k in sorted(KEYS))}")
    for key in ("controllers", "mass_uncertainty", "deviation_mm", "directions"):
        if key not in spec:
            raise ScenarioError(f"`{key}` is missing")
    mass = _axis("mass_uncertainty", spec["mass_uncertainty"])
    if (u := next((u for u in mass if u <= -1.0), None)) is not None:
        raise ScenarioError(f"`mass_uncertainty`: {u} is out of range: the plant's masses are nominal × (1 + u), so u must exceed −1")
    fixed = {}
    set_by = {}  # FMU parameter -> the key that sets it: one key each, so order cannot matter

    def owned(key, elements):
        for e in elements:
            if e in set_by:
                raise ScenarioError(f"`{key}`: sets `{e}`, which `{set_by[e]}` sets too")
            set_by[e] = key
        return elements

    for name, value in sorted(_table("fixed", spec.get("fixed", {})).items()):
        key = f"fixed.{name}"
        elements = owned(key, _elements(key, name, model))
        values = value if isinstance(value, list) else [value] * len(elements)
        if isinstance(value, list) and (len(elements) == 1 or len(value) != len(elements)):
            raise ScenarioError(f"`{key}`: takes one number{'' if len(elements) == 1 else f' or {len(elements)}'}")
        fixed.update((e, _value(key, e, _number(key, v), model)) for e, v in zip(elements, values))
    params = []
    for name, axis in sorted(_table("params", spec.get("params", {})).items()):
        key = f"params.{name}"
        elements = owned(key, _elements(key, name, model))
        values = _axis(key, axis)
        for e in elements:
            for x in values:
                _value(key, e, x, model)
        params.append(Param(name, tuple(elements), values))
    boundary = {**BOUNDARY, **_table("boundary", spec.get("boundary", {}))}
    for k in boundary:
        if k not in BOUNDARY:
            raise ScenarioError(f"`boundary.{k}`: unknown key, expected `factor`, `resolution` or `nominal_deviation_mm`")
    factor, resolution = (_number(f"boundary.{k}", boundary[k]) for k in ("factor", "resolution"))
    if factor <= 1.0:
        raise ScenarioError(f"`boundary.factor` = {factor}: must be a finite number above 1")
    if resolution < MIN_RESOLUTION:
        raise ScenarioError(f"`boundary.resolution` = {resolution}: must be a finite number of at least {MIN_RESOLUTION}")
    nominal = _vector("boundary.nominal_deviation_mm", boundary["nominal_deviation_mm"])
    _unit("boundary.nominal_deviation_mm", nominal)
    deviation = _axis("deviation_mm", spec["deviation_mm"])
    # Increasing, so that a mass line is a bisection's bracket (as quadleg map requires).
    for key, values in (("mass_uncertainty", mass), ("deviation_mm", deviation)):
        for a, b in zip(values, values[1:]):
            if b <= a:
                raise ScenarioError(f"`{key}`: the values must increase, but {b} follows {a}")
    s = Scenario(
        controllers=_controllers(spec["controllers"], model),
        params=tuple(params),
        directions=_directions(spec["directions"]),
        deviation_mm=deviation,
        mass_uncertainty=mass,
        fixed=tuple(fixed.items()),
        boundary=(factor, resolution, nominal),
    )
    if len(s) > MAX_POINTS:
        keys = " × ".join(["`controllers`", *(f"`params.{p.name}`" for p in s.params), "`directions`", "`deviation_mm`", "`mass_uncertainty`"])
        raise ScenarioError(f"the grid has {len(s)} points, more than the limit of {MAX_POINTS} ({keys}); split it into several maps")
    return s


def _table(key, value):
    if not isinstance(value, dict):
        raise ScenarioError(f"`{key}`: must be a table")
    return value


def _number(key, x):
    if isinstance(x, bool) or not isinstance(x, (int, float)):
        raise ScenarioError(f"`{key}`: {x!r} is not a number")
    x = float(x)
    if not math.isfinite(x):
        raise ScenarioError(f"`{key}`: contains {x}, which is not a finite number")
    return x


def _axis(key, spec):
    """An axis's values: `{ from, to, count }`, `{ values = [...] }` or a bare list."""
    if isinstance(spec, dict):
        form = ["values"] if "values" in spec else ["from", "to", "count"]
        for k in spec:
            if k not in form:
                raise ScenarioError(f"`{key}.{k}`: unknown key; an axis is {{ from, to, count }}, {{ values = [...] }} or a list")
        for k in form:
            if k not in spec:
                raise ScenarioError(f"`{key}.{k}` is missing")
        if "values" in spec:
            spec = spec["values"]
        else:
            count = spec["count"]
            if isinstance(count, bool) or not isinstance(count, int):
                raise ScenarioError(f"`{key}`: count = {count!r} is not a whole number")
            if count < 1:
                raise ScenarioError(f"`{key}`: count must be at least 1")
            if count > MAX_POINTS:
                raise ScenarioError(f"`{key}`: count = {count} is more than the limit of {MAX_POINTS} points")
            a, b = _number(key, spec["from"]), _number(key, spec["to"])
            return (a,) if count == 1 else tuple(a + (b - a) * i / (count - 1) for i in range(count))
    if not isinstance(spec, list):
        raise ScenarioError(f"`{key}`: an axis is {{ from, to, count }}, {{ values = [...] }} or a list")
    if not spec:
        raise ScenarioError(f"`{key}`: the axis is empty")
    return tuple(_number(key, x) for x in spec)


def _controllers(names, model):
    if not isinstance(names, list) or not names:
        raise ScenarioError("`controllers` must name at least one controller")
    known = {n.lower(): n for n in model.controllers}
    for n in names:
        if not isinstance(n, str) or n.lower() not in known:
            raise ScenarioError(f"`controllers`: unknown controller `{n}`: expected one of {', '.join(model.controllers)}")
    return tuple(known[n.lower()] for n in names)


def _directions(spec):
    """Each direction, normalised with the sum of squares in the Rust side's order."""
    if not isinstance(spec, list) or not spec:
        raise ScenarioError("`directions`: the axis is empty")
    return tuple(_unit("directions", _vector("directions", d)) for d in spec)


def _unit(key, d):
    """`d / |d|`; its length must be a positive, finite double."""
    n = math.sqrt((d[0] * d[0] + d[1] * d[1]) + d[2] * d[2])
    if not (math.isfinite(n) and n > 0.0):
        raise ScenarioError(f"`{key}`: {list(d)} has no direction: its length is not a positive finite number")
    return tuple(x / n for x in d)


def _vector(key, v):
    if not isinstance(v, list) or len(v) != 3:
        raise ScenarioError(f"`{key}`: {v!r} is not a 3-vector")
    return tuple(_number(key, x) for x in v)


def _elements(key, name, model):
    """The FMU parameters that scenario key `key` (naming `name`) sets."""
    base = name.split("[")[0]
    if base in RESERVED:
        raise ScenarioError(f"`{key}`: the map sets `{base}` itself, or does not use it")
    elements = model.elements(name)
    if not elements or any(model.parameters[e].type not in ("Real", "Integer") for e in elements):
        raise ScenarioError(f"`{key}`: `{name}` is not a Real or Integer FMU parameter of the model")
    return elements


def _value(key, element, x, model):
    """`x` as the FMU parameter `element` takes it, within its declared range."""
    v = model.parameters[element]
    if v.integer and not x.is_integer():
        raise ScenarioError(f"`{key}`: `{element}` = {x}: must be a whole number")
    if (v.min is not None and x < v.min) or (v.max is not None and x > v.max):
        raise ScenarioError(f"`{key}`: `{element}` = {x}: must lie in [{v.min}, {v.max}]")
    return int(x) if v.integer else x
