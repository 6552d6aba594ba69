"""Dataset configs: YAML or TOML files, validated into a frozen `DatasetConfig`.

Every key is checked; an unknown key or a bad value raises `ConfigError` naming the dotted key.
Named configs (`demo`, `paper`) are `workflows/configs/dataset_<name>.{yaml,toml}`.
"""

from __future__ import annotations

import hashlib
import itertools
import json
import math
import re
import tomllib
from collections.abc import Mapping
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

from r2pvae.data.schema import MATERIALS
from r2pvae.parameters import PARAMETER_NAMES, VELOCITIES

CONFIG_DIR = Path(__file__).resolve().parent.parent / "configs"
SAMPLING_METHODS = ("uniform", "latin_hypercube")
#: The paper's output times (s) for the time-series option: 0, 2, ..., 12 µs.
TIME_SERIES = (0.0, 2.0e-6, 4.0e-6, 6.0e-6, 8.0e-6, 10.0e-6, 12.0e-6)


class ConfigError(ValueError):
    """A dataset config is invalid; `key` is the dotted key at fault."""

    def __init__(self, key: str, message: str) -> None:
        self.key = key
        super().__init__(f"{key}: {message}")


@dataclass(frozen=True)
class SceneConfig:
    """Which scene, at which resolution, speeds (names) and output times (s)."""

    name: str = "flyer_plate"
    nr: int = 64
    nz: int = 488
    velocities: tuple[str, ...] = ("low", "medium", "high")
    times: tuple[float, ...] = (12.0e-6,)
    overrides: dict[str, Any] = field(default_factory=dict)


@dataclass(frozen=True)
class DatasetConfig:
    """A whole dataset: sizes, seed, sampling, split, scene, radiography and storage."""

    name: str
    n_samples: int
    seed: int = 0
    shard_size: int = 100
    sampling: str = "uniform"
    box: dict[str, tuple[float, float]] = field(default_factory=dict)
    split: tuple[float, float, float] = (0.8, 0.1, 0.1)
    scene: SceneConfig = field(default_factory=SceneConfig)
    materials: tuple[str, ...] = MATERIALS
    radiography: dict[str, Any] = field(default_factory=dict)
    compression: str | None = None

    @property
    def n_shards(self) -> int:
        return math.ceil(self.n_samples / self.shard_size)

    def to_dict(self) -> dict[str, Any]:
        """Plain JSON-able form (tuples as lists); `from_mapping` reads it back."""
        return json.loads(json.dumps(asdict(self)))

    def to_json(self) -> str:
        return json.dumps(self.to_dict(), sort_keys=True, indent=1)

    def digest(self) -> str:
        """SHA-256 of the canonical JSON: a resumed run must match it."""
        return hashlib.sha256(self.to_json().encode()).hexdigest()


_TOP_KEYS = {"name", "n_samples", "seed", "shard_size", "sampling", "split", "scene",
             "materials", "radiography", "storage"}
_SCENE_KEYS = {"name", "nr", "nz", "velocities", "times", "overrides"}


def load_config(name_or_path: str | Path, overrides: Mapping[str, Any] | None = None
                ) -> DatasetConfig:
    """Read a named config (`demo`, `paper`) or a `.yaml`/`.yml`/`.toml` file.

    `overrides` maps dotted keys (`n_samples`, `scene.nr`, `sampling.method`) to values.
    """
    path = resolve_config_path(name_or_path)
    text = path.read_text(encoding="utf-8")
    try:
        document = tomllib.loads(text) if path.suffix == ".toml" else read_yaml(text)
    except (tomllib.TOMLDecodeError, ValueError) as error:
        raise ConfigError(str(path), f"not valid {path.suffix[1:].upper()}: "
                                     f"{_one_line(error)}") from None
    if not isinstance(document, dict):
        raise ConfigError(str(path), "must hold a mapping of keys")
    for key, value in (overrides or {}).items():
        _set_dotted(document, key, value)
    return from_mapping(document)


#: Floats as YAML 1.2 and Python write them (YAML 1.1 wants a dot and a signed exponent:
#: it reads `5.1e5` as a string).
_FLOAT = re.compile(r"^[-+]?(?:[0-9][0-9_]*\.[0-9_]*(?:[eE][-+]?[0-9]+)?"
                    r"|\.[0-9][0-9_]*(?:[eE][-+]?[0-9]+)?|[0-9][0-9_]*[eE][-+]?[0-9]+)$")


def _yaml_loader():
    import yaml

    class Loader(yaml.SafeLoader):
        """SafeLoader that reads every decimal number with a dot or an exponent as a float."""

    Loader.yaml_implicit_resolvers = {k: list(v) for k, v in
                                      yaml.SafeLoader.yaml_implicit_resolvers.items()}
    for first in "-+0123456789.":
        Loader.yaml_implicit_resolvers.setdefault(first, []).insert(
            0, ("tag:yaml.org,2002:float", _FLOAT))
    return Loader


def parse_overrides(pairs: list[str]) -> dict[str, Any]:
    """`-s KEY=VALUE` pairs as {key: value}, each value read by `read_yaml`; `ConfigError`
    naming the pair or key when malformed."""
    result = {}
    for pair in pairs:
        key, sep, value = pair.partition("=")
        if not sep or not key:
            raise ConfigError(pair, "override must be KEY=VALUE")
        try:
            result[key] = read_yaml(value)
        except ValueError as error:
            raise ConfigError(key, f"value {value!r} is not valid YAML: {error}") from None
    return result


def read_yaml(text: str) -> Any:
    """Parse YAML with numbers read as written (`5.1e5` is a float); `ValueError` if invalid."""
    import yaml

    try:
        return yaml.load(text, Loader=_yaml_loader())
    except yaml.YAMLError as error:
        raise ValueError(_one_line(error)) from None


def _one_line(error: Exception) -> str:
    return " ".join(str(error).split())


def resolve_config_path(name_or_path: str | Path) -> Path:
    """The file of a named config, or the given path (checked to exist)."""
    path = Path(name_or_path)
    if path.suffix in (".yaml", ".yml", ".toml"):
        if not path.is_file():
            raise ConfigError("config", f"no such file {str(path)!r}")
        return path
    for suffix in (".yaml", ".toml"):
        candidate = CONFIG_DIR / f"dataset_{name_or_path}{suffix}"
        if candidate.is_file():
            return candidate
    named = sorted(p.stem.removeprefix("dataset_") for p in CONFIG_DIR.glob("dataset_*"))
    raise ConfigError("config", f"{str(name_or_path)!r} is neither a .yaml/.toml file nor a "
                                f"named config ({', '.join(named)})")


def _set_dotted(document: dict, key: str, value: Any) -> None:
    *parents, last = key.split(".")
    node = document
    for part in parents:
        node = node.setdefault(part, {})
        if not isinstance(node, dict):
            raise ConfigError(key, f"{part!r} is not a table")
    node[last] = value


def from_mapping(document: Mapping[str, Any]) -> DatasetConfig:
    """Validate a config document (as read from YAML/TOML, or `DatasetConfig.to_dict()`)."""
    _no_unknown("", document, _TOP_KEYS | {"box", "compression"})
    if "name" not in document or "n_samples" not in document:
        raise ConfigError("name" if "name" not in document else "n_samples", "is required")
    sampling = document.get("sampling", {})
    if isinstance(sampling, str):  # the to_dict() form
        sampling = {"method": sampling, "box": document.get("box", {})}
    _no_unknown("sampling.", sampling, {"method", "box"})
    storage = document.get("storage", {"compression": document.get("compression")})
    _no_unknown("storage.", storage, {"compression"})
    return DatasetConfig(
        name=_string("name", document["name"]),
        n_samples=_positive_int("n_samples", document["n_samples"]),
        seed=_int("seed", document.get("seed", 0), minimum=0),
        shard_size=_positive_int("shard_size", document.get("shard_size", 100)),
        sampling=_choice("sampling.method", sampling.get("method", "uniform"), SAMPLING_METHODS),
        box=_box(sampling.get("box") or {}),
        split=_split(document.get("split", (0.8, 0.1, 0.1))),
        scene=_scene(document.get("scene", {})),
        materials=_materials(document.get("materials", MATERIALS)),
        radiography=_mapping("radiography", document.get("radiography", {})),
        compression=_compression(storage.get("compression")),
    )


def _no_unknown(prefix: str, table: Any, allowed: set[str]) -> None:
    if not isinstance(table, Mapping):
        raise ConfigError(prefix.rstrip(".") or "config", f"must be a table, got {table!r}")
    for key in table:
        if key not in allowed:
            known = ", ".join(sorted(allowed))
            raise ConfigError(prefix + str(key), f"unknown key (known: {known})")


def _string(key: str, value: Any) -> str:
    if not isinstance(value, str) or not value:
        raise ConfigError(key, f"must be a non-empty string, got {value!r}")
    return value


def _int(key: str, value: Any, minimum: int) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or value < minimum:
        raise ConfigError(key, f"must be an integer ≥ {minimum}, got {value!r}")
    return value


def _positive_int(key: str, value: Any) -> int:
    return _int(key, value, minimum=1)


def _choice(key: str, value: Any, allowed: tuple[str, ...]) -> str:
    if value not in allowed:
        raise ConfigError(key, f"must be one of {', '.join(allowed)}, got {value!r}")
    return value


def _mapping(key: str, value: Any) -> dict[str, Any]:
    if not isinstance(value, Mapping):
        raise ConfigError(key, f"must be a table, got {value!r}")
    return json.loads(json.dumps(dict(value)))


def _number(key: str, value: Any) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise ConfigError(key, f"must be a finite number, got {value!r}")
    return float(value)


def _box(box: Any) -> dict[str, tuple[float, float]]:
    """Per-parameter sampling ranges that replace the paper's (legal values outside it too)."""
    _no_unknown("sampling.box.", box, set(PARAMETER_NAMES))
    result = {}
    for name, pair in box.items():
        key = f"sampling.box.{name}"
        if not isinstance(pair, list | tuple) or len(pair) != 2:
            raise ConfigError(key, f"must be [low, high], got {pair!r}")
        lo, hi = _number(key, pair[0]), _number(key, pair[1])
        if hi < lo:
            raise ConfigError(key, f"high {hi!r} below low {lo!r}")
        result[name] = (lo, hi)
    return result


def _split(value: Any) -> tuple[float, float, float]:
    if isinstance(value, Mapping):
        _no_unknown("split.", value, {"train", "validation", "test"})
        value = [value.get(k, 0.0) for k in ("train", "validation", "test")]
    if not isinstance(value, list | tuple) or len(value) != 3:
        raise ConfigError("split", f"must be train/validation/test fractions, got {value!r}")
    fractions = tuple(_number("split", v) for v in value)
    if min(fractions) < 0 or abs(sum(fractions) - 1.0) > 1e-9:
        raise ConfigError("split", f"fractions must be ≥ 0 and sum to 1, got {fractions}")
    return fractions  # type: ignore[return-value]


def _scene(table: Any) -> SceneConfig:
    _no_unknown("scene.", table, _SCENE_KEYS)
    velocities = table.get("velocities", ["low", "medium", "high"])
    if isinstance(velocities, str) or not velocities:
        raise ConfigError("scene.velocities", f"must be a list of names, got {velocities!r}")
    for v in velocities:
        _choice("scene.velocities", v, tuple(VELOCITIES))
    if len(set(velocities)) != len(velocities):
        raise ConfigError("scene.velocities", f"duplicate names in {velocities!r}")
    times = table.get("times", [12.0e-6])
    if times == "series":
        times = list(TIME_SERIES)
    if isinstance(times, str) or not isinstance(times, list | tuple) or not times:
        raise ConfigError("scene.times", f"must be a list of seconds or 'series', got {times!r}")
    times = tuple(_number("scene.times", t) for t in times)
    if any(b <= a for a, b in itertools.pairwise(times)) or times[0] < 0:
        raise ConfigError("scene.times", f"must be ≥ 0 and strictly increasing, got {times}")
    return SceneConfig(
        name=_string("scene.name", table.get("name", "flyer_plate")),
        nr=_positive_int("scene.nr", table.get("nr", 64)),
        nz=_positive_int("scene.nz", table.get("nz", 488)),
        velocities=tuple(velocities),
        times=times,
        overrides=_mapping("scene.overrides", table.get("overrides", {})),
    )


def _materials(value: Any) -> tuple[str, ...]:
    if isinstance(value, str) or not isinstance(value, list | tuple):
        raise ConfigError("materials", f"must be a list of names, got {value!r}")
    for m in value:
        _choice("materials", m, MATERIALS)
    if "aluminum" not in value:
        raise ConfigError("materials", "must include 'aluminum'")
    return tuple(value)


def _compression(value: Any) -> str | None:
    if value in (None, "none"):
        return None
    return _choice("storage.compression", value, ("gzip", "lzf"))
