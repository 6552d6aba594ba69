"""Load a scene (built-in name or TOML path), apply overrides, validate into typed objects."""

from __future__ import annotations

import dataclasses
import itertools
import tomllib
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import tomli_w

from hydro import materials as mat
from hydro.scene import checks
from hydro.scene.errors import SceneError
from hydro.scene.gauges import parse_gauges
from hydro.scene.model import (
    BOUNDARY_KINDS,
    BOUNDARY_SIDES,
    OPTIONAL_FIELDS,
    REMAP_ORDERS,
    Boundaries,
    Boundary,
    Grid,
    InflowState,
    Output,
    Region,
    Scene,
    SolverOptions,
    TimeControl,
)
from hydro.scene.overrides import apply_overrides
from hydro.scenes import builtin_scene_text, builtin_scenes

TOP_LEVEL_KEYS = (
    "name",
    "description",
    "grid",
    "time",
    "materials",
    "regions",
    "boundaries",
    "output",
    "gauges",
    "solver",
)
REGION_KEYS = tuple(f.name for f in dataclasses.fields(Region))
STATE_KEYS = ("pressure", "specific_energy", "temperature")


def load_scene(name_or_path: str | Path, overrides: Mapping[str, Any] | None = None) -> Scene:
    """A validated `Scene` from a built-in name (`hydro list`) or a TOML file path.

    `overrides` maps dotted keys to values, e.g. `{"grid.nr": 16,
    "regions.flyer.velocity_z": -5.0e5, "materials.aluminum.porosity.ps": 6e9}`.
    Raises `SceneError` naming the offending key and value.
    """
    text, default_name, base = _scene_source(name_or_path)
    try:
        document = tomllib.loads(text)
    except tomllib.TOMLDecodeError as error:
        raise SceneError("scene", str(name_or_path), f"is not valid TOML: {error}") from error
    document = apply_overrides(document, overrides)
    scene = scene_from_document(document, default_name, base)
    if scene.name == "flyer_plate":
        from hydro.scenes import flyer_plate

        flyer_plate.warn_speed(scene)
    return scene


def _scene_source(name_or_path: str | Path) -> tuple[str, str, Path | None]:
    name = str(name_or_path)
    if name in builtin_scenes():
        return builtin_scene_text(name), name, None
    path = Path(name)
    if path.suffix == ".toml" and path.is_file():
        return path.read_text(encoding="utf-8"), path.stem, path.resolve().parent
    raise SceneError(
        "scene", name, f"neither a built-in scene ({', '.join(builtin_scenes())}) nor a TOML file"
    )


def scene_from_document(document: Mapping[str, Any], default_name: str = "scene",
                        base: Path | None = None) -> Scene:
    """Validate a raw scene document (a parsed TOML mapping) into a `Scene`; relative table
    paths (`eos = { model = "table", path = ... }`) resolve against `base` (the scene file's
    directory; the working directory when None)."""
    checks.reject_unknown(document, TOP_LEVEL_KEYS, "")
    grid = _grid(checks.table(document, "grid", ""))
    time = _time(checks.table(document, "time", ""))
    materials = _materials(checks.table(document, "materials", ""), base)
    regions = _regions(document.get("regions"), materials, grid)
    boundaries = _boundaries(checks.table(document, "boundaries", "", default={}), grid, materials)
    output = _output(checks.table(document, "output", "", default={}))
    gauges = parse_gauges(document.get("gauges"), grid, materials)
    solver = _solver(checks.table(document, "solver", "", default={}))
    return Scene(
        name=checks.string(document, "name", "", default=default_name),
        description=checks.string(document, "description", "", default=""),
        grid=grid,
        time=time,
        materials=materials,
        regions=regions,
        boundaries=boundaries,
        output=output,
        gauges=gauges,
        solver=solver,
        toml=tomli_w.dumps(document),
    )


def _grid(raw: dict) -> Grid:
    checks.reject_unknown(raw, ("nr", "nz", "r", "z", "geometry"), "grid")
    geometry = checks.string(
        raw, "geometry", "grid", default="cylindrical", choices=("cylindrical", "planar")
    )
    r = checks.interval(raw, "r", "grid")
    if geometry == "cylindrical" and r[0] < 0.0:
        raise SceneError("grid.r", list(r), "cylindrical radii must be ≥ 0")
    return Grid(
        nr=checks.integer(raw, "nr", "grid"),
        nz=checks.integer(raw, "nz", "grid"),
        r=r,
        z=checks.interval(raw, "z", "grid"),
        geometry=geometry,
    )


def _time(raw: dict) -> TimeControl:
    checks.reject_unknown(raw, ("end", "outputs", "cfl", "max_steps"), "time")
    end = checks.number(raw, "end", "time", positive=True)
    outputs_raw = raw.get("outputs", [end])
    if not isinstance(outputs_raw, list) or not outputs_raw:
        raise SceneError("time.outputs", outputs_raw, "must be a non-empty array of times")
    outputs = tuple(
        checks.number({"t": t}, "t", "time.outputs", non_negative=True) for t in outputs_raw
    )
    if any(b <= a for a, b in itertools.pairwise(outputs)):
        raise SceneError("time.outputs", outputs_raw, "must be strictly increasing")
    if outputs[-1] > end * (1.0 + 1e-12):
        raise SceneError("time.outputs", outputs_raw, f"must not exceed time.end = {end!r}")
    cfl = checks.number(raw, "cfl", "time", default=0.5, positive=True)
    if cfl > 1.0:
        raise SceneError("time.cfl", cfl, "must be in (0, 1]")
    max_steps = checks.integer(raw, "max_steps", "time", default=1_000_000)
    return TimeControl(end=end, outputs=outputs, cfl=cfl, max_steps=max_steps)


def _model(raw: dict, path: str, registry: Mapping[str, type]) -> Any:
    """Construct the parameter class named by `raw["model"]`, checking keys and values."""
    model = checks.string(raw, "model", path, choices=tuple(registry))
    cls = registry[model]
    fields = {f.name: f for f in dataclasses.fields(cls) if f.init}
    checks.reject_unknown(raw, ("model", *fields), path)
    kwargs = {}
    for name, f in fields.items():
        required = f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING
        if name in raw:
            kwargs[name] = checks.number(raw, name, path)
        elif required:
            raise SceneError(f"{path}.{name}", None, f"missing parameter of model {model!r}")
    try:
        return cls(**kwargs)
    except mat.ParameterError as error:
        raise SceneError(f"{path}.{error.field}", error.value, error.reason) from error


def _table_eos(raw: dict, path: str, base: Path | None) -> mat.TabulatedEos:
    """`eos = { model = "table", path = "...", material_id = N }` (docs/materials.md)."""
    checks.reject_unknown(raw, ("model", "path", "material_id"), path)
    file = Path(checks.string(raw, "path", path))
    material_id = checks.integer(raw, "material_id", path, default=None, minimum=0)
    if not file.is_absolute():
        file = (base if base is not None else Path.cwd()) / file
    try:
        return mat.TabulatedEos.from_file(file, material_id)
    except mat.SesameError as error:
        raise SceneError(f"{path}.path", str(file), str(error)) from error


def _eos(raw: dict, path: str, base: Path | None) -> Any:
    if raw.get("model") == mat.TabulatedEos.model:
        return _table_eos(raw, path, base)
    return _model(raw, path, {**mat.EOS_MODELS, mat.TabulatedEos.model: mat.TabulatedEos})


def _materials(raw: dict, base: Path | None = None) -> dict[str, mat.Material]:
    if not raw:
        raise SceneError("materials", raw, "a scene needs at least one material")
    materials: dict[str, mat.Material] = {}
    for name, table in raw.items():
        path = f"materials.{name}"
        if not isinstance(table, Mapping):
            raise SceneError(path, table, "must be a table")
        checks.reject_unknown(table, ("eos", "porosity", "strength", "tension_limit"), path)
        eos = _eos(checks.table(table, "eos", path), f"{path}.eos", base)
        porosity = strength = None
        if "porosity" in table:
            porosity = _model(
                checks.table(table, "porosity", path), f"{path}.porosity", mat.POROSITY_MODELS
            )
        if "strength" in table:
            strength = _model(
                checks.table(table, "strength", path), f"{path}.strength", mat.STRENGTH_MODELS
            )
        try:
            materials[name] = mat.Material(name=name, eos=eos, porosity=porosity, strength=strength,
                                           tension_limit=checks.tension_limit(table, path))
        except mat.ParameterError as error:
            raise SceneError(f"{path}.{error.field}", error.value, error.reason) from error
    return materials


def _regions(raw: Any, materials: dict[str, mat.Material], grid: Grid) -> tuple[Region, ...]:
    if not isinstance(raw, list) or not raw:
        raise SceneError("regions", raw, "a scene needs at least one [[regions]] table")
    regions: list[Region] = []
    for index, table in enumerate(raw):
        if not isinstance(table, Mapping):
            raise SceneError(f"regions[{index}]", table, "must be a table")
        name = checks.string(table, "name", f"regions[{index}]")
        path = f"regions.{name}"
        if any(r.name == name for r in regions):
            raise SceneError(f"{path}.name", name, "region names must be unique")
        checks.reject_unknown(table, REGION_KEYS, path)
        material = checks.string(table, "material", path)
        if material not in materials:
            raise SceneError(
                f"{path}.material",
                material,
                f"unknown material (materials: {', '.join(materials)})",
            )
        given_state = [k for k in STATE_KEYS if k in table]
        if len(given_state) > 1:
            raise SceneError(
                path, given_state, "give at most one of pressure, specific_energy, temperature"
            )
        r, z = checks.interval(table, "r", path), checks.interval(table, "z", path)
        if r[1] <= grid.r[0] or r[0] >= grid.r[1] or z[1] <= grid.z[0] or z[0] >= grid.z[1]:
            raise SceneError(path, {"r": list(r), "z": list(z)}, "lies entirely outside the grid")
        density = checks.number(table, "density", path, default=None, positive=True)
        if density is None and materials[material].reference_density is None:
            raise SceneError(
                f"{path}.density", None, f"material {material!r} has no reference density: give one"
            )
        regions.append(
            Region(
                name=name,
                material=material,
                r=r,
                z=z,
                velocity_r=checks.number(table, "velocity_r", path, default=0.0),
                velocity_z=checks.number(table, "velocity_z", path, default=0.0),
                density=density,
                pressure=checks.number(table, "pressure", path, default=None),
                specific_energy=checks.number(table, "specific_energy", path, default=None),
                temperature=checks.number(table, "temperature", path, default=None, positive=True),
            )
        )
    return tuple(regions)


def _boundary(raw: Any, side: str, grid: Grid, materials: dict[str, mat.Material]) -> Boundary:
    path = f"boundaries.{side}"
    if isinstance(raw, str):
        raw = {"kind": raw}
    if not isinstance(raw, Mapping):
        raise SceneError(path, raw, "must be a boundary kind or a table with `kind`")
    kind = checks.string(raw, "kind", path, choices=BOUNDARY_KINDS)
    if kind == "axis":
        if side != "r_min" or grid.geometry != "cylindrical" or grid.r[0] != 0.0:
            raise SceneError(
                path, kind, "axis is only the r_min side of a cylindrical grid starting at r = 0"
            )
    elif side == "r_min" and grid.geometry == "cylindrical" and grid.r[0] == 0.0:
        raise SceneError(path, kind, "a cylindrical grid starting at r = 0 needs r_min = 'axis'")
    if kind != "inflow":
        checks.reject_unknown(raw, ("kind",), path)
        return Boundary(kind=kind)
    checks.reject_unknown(
        raw, ("kind", "material", "density", "velocity_r", "velocity_z", "pressure"), path
    )
    material = checks.string(raw, "material", path)
    if material not in materials:
        raise SceneError(
            f"{path}.material", material, f"unknown material (materials: {', '.join(materials)})"
        )
    state = InflowState(
        material=material,
        density=checks.number(raw, "density", path, positive=True),
        velocity_r=checks.number(raw, "velocity_r", path, default=0.0),
        velocity_z=checks.number(raw, "velocity_z", path, default=0.0),
        pressure=checks.number(raw, "pressure", path, default=0.0),
    )
    return Boundary(kind="inflow", inflow=state)


def _boundaries(raw: dict, grid: Grid, materials: dict[str, mat.Material]) -> Boundaries:
    checks.reject_unknown(raw, BOUNDARY_SIDES, "boundaries")
    axis_default = "axis" if grid.geometry == "cylindrical" and grid.r[0] == 0.0 else "reflect"
    defaults = {"r_min": axis_default, "r_max": "outflow", "z_min": "outflow", "z_max": "outflow"}
    sides = {s: _boundary(raw.get(s, defaults[s]), s, grid, materials) for s in BOUNDARY_SIDES}
    return Boundaries(**sides)


def _solver(raw: dict) -> SolverOptions:
    checks.reject_unknown(raw, ("remap_order", "threads"), "solver")
    order = raw.get("remap_order", 2)
    if isinstance(order, bool) or not isinstance(order, int) or order not in REMAP_ORDERS:
        raise SceneError("solver.remap_order", order,
                         "must be 1 (donor cell, first order) or 2 (van Leer, second order)")
    threads = raw.get("threads", 1)
    if isinstance(threads, bool) or not isinstance(threads, int) or threads < 1:
        raise SceneError("solver.threads", threads, "must be a whole number of threads, ≥ 1")
    return SolverOptions(remap_order=int(order), threads=int(threads))


def _output(raw: dict) -> Output:
    checks.reject_unknown(raw, ("fields", "gauge_every"), "output")
    fields = raw.get("fields", [])
    if not isinstance(fields, list):
        raise SceneError("output.fields", fields, "must be an array of field names")
    allowed = ("density", "partial_density", *OPTIONAL_FIELDS)
    for name in fields:
        if name not in allowed:
            raise SceneError(
                "output.fields", name, f"unknown field (allowed: {', '.join(allowed)})"
            )
    return Output(fields=tuple(f for f in fields if f in OPTIONAL_FIELDS),
                  gauge_every=checks.integer(raw, "gauge_every", "output", default=1))
