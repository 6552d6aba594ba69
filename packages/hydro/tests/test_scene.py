"""Scene format: loading, overrides, round trip, and every invalid case naming its key."""

from __future__ import annotations

import tomllib

import pytest
import tomli_w

from hydro import SceneError, load_scene
from hydro.scene import scene_from_document
from hydro.scenes import builtin_scene_text, builtin_scenes
from hydro.scenes import flyer_plate as fp


def test_flyer_plate_is_builtin_with_contract_names():
    assert "flyer_plate" in builtin_scenes()
    scene = load_scene("flyer_plate")
    assert scene.material_names == ("steel", "aluminum")
    assert [r.name for r in scene.regions] == ["flyer", "case_wall", "case_bottom", "sample"]
    assert (scene.grid.nr, scene.grid.nz) == (64, 488)
    assert scene.grid.dr == pytest.approx(0.025) and scene.grid.dz == pytest.approx(0.025)
    assert scene.region("flyer").velocity_z == -fp.speed("high")
    assert scene.boundaries.r_min.kind == "axis"


def test_flyer_plate_aluminium_is_the_visualisation_row():
    aluminum = load_scene("flyer_plate").materials["aluminum"]
    expected = fp.figure_parameters("fig_density_rad_vis")
    for name, value in expected.items():
        owner = aluminum.eos if fp.PARAMETER_TABLE[name] == "eos" else aluminum.porosity
        assert getattr(owner, name) == value


def test_overrides_reach_regions_by_name_and_material_tables():
    scene = load_scene(
        "flyer_plate",
        {"grid.nr": 16, "grid.nz": 122, **fp.overrides("low", {"ps": 6.0e9, "ce": 3.0e5})},
    )
    assert scene.grid.nr == 16 and scene.grid.dr == pytest.approx(0.1)
    assert scene.region("flyer").velocity_z == -5.0e4
    assert scene.materials["aluminum"].porosity.ps == 6.0e9
    assert scene.materials["aluminum"].porosity.ce == 3.0e5


def test_values_outside_the_sampling_box_are_legal():
    scene = load_scene("flyer_plate", fp.overrides(1.0e6, {"ps": 2.0e10, "ce": 1.0e5, "n": 5.0}))
    assert scene.materials["aluminum"].porosity.ps == 2.0e10


def test_resolved_toml_round_trips(tmp_path):
    scene = load_scene("flyer_plate", {"regions.flyer.velocity_z": -1.0e5, "grid.nr": 8})
    path = tmp_path / "resolved.toml"
    path.write_text(scene.toml)
    again = load_scene(path)
    assert again.toml == scene.toml
    assert again.region("flyer").velocity_z == -1.0e5 and again.grid.nr == 8


def test_tomli_w_round_trips_builtin_documents():
    for name in builtin_scenes():
        document = tomllib.loads(builtin_scene_text(name))
        assert tomllib.loads(tomli_w.dumps(document)) == document


def _document() -> dict:
    return tomllib.loads(builtin_scene_text("flyer_plate"))


INVALID_OVERRIDES = [
    ({"grid.bogus": 1}, "grid.bogus"),
    ({"materials.steel.eos.bogus": 1.0}, "materials.steel.eos.bogus"),
    ({"materials.aluminum.eos.rho0": -2.7}, "materials.aluminum.eos.rho0"),
    ({"materials.aluminum.eos.rho0": 0.0}, "materials.aluminum.eos.rho0"),
    ({"materials.steel.eos.cs": 0.0}, "materials.steel.eos.cs"),
    ({"materials.aluminum.porosity.rho_p": 2.9}, "materials.aluminum.porosity.rho_p"),
    ({"materials.aluminum.porosity.rho_p": 2.771}, "materials.aluminum.porosity.rho_p"),
    ({"materials.aluminum.porosity.ce": 6.0e5}, "materials.aluminum.porosity.ce"),
    ({"materials.aluminum.porosity.n": 0.0}, "materials.aluminum.porosity.n"),
    ({"materials.aluminum.porosity.n": -1.0}, "materials.aluminum.porosity.n"),
    ({"materials.aluminum.eos.model": "tabular"}, "materials.aluminum.eos.model"),
    ({"regions.sample.material": "copper"}, "regions.sample.material"),
    ({"regions.flyer.velocity_z": "fast"}, "regions.flyer.velocity_z"),
    ({"regions.flyer.velocity_z": True}, "regions.flyer.velocity_z"),
    ({"regions.sample.density": -2.0}, "regions.sample.density"),
    ({"regions.nosuch.velocity_z": -1.0}, "regions.nosuch"),
    ({"grid.nr": 0}, "grid.nr"),
    ({"grid.nz": 12.5}, "grid.nz"),
    ({"grid.geometry": "spherical"}, "grid.geometry"),
    ({"time.outputs": [1.0e-6, 20.0e-6]}, "time.outputs"),
    ({"time.cfl": 1.5}, "time.cfl"),
    ({"boundaries.z_max": "open"}, "boundaries.z_max.kind"),
    ({"boundaries.r_max": "axis"}, "boundaries.r_max"),
    ({"output.fields": ["density", "entropy"]}, "output.fields"),
]


@pytest.mark.parametrize(
    ("overrides", "key"), INVALID_OVERRIDES, ids=[k for _, k in INVALID_OVERRIDES]
)
def test_invalid_scene_names_the_key(overrides, key):
    with pytest.raises(SceneError) as info:
        load_scene("flyer_plate", overrides)
    assert info.value.key == key
    assert key in str(info.value)


def test_pe_not_below_ps_names_the_key():
    with pytest.raises(SceneError) as info:
        load_scene("flyer_plate", {"materials.aluminum.porosity.pe": 9.0e9})
    assert info.value.key in ("materials.aluminum.porosity.pe", "materials.aluminum.porosity.ps")
    assert "9000000000.0" in str(info.value)


@pytest.mark.parametrize(
    ("path", "key"),
    [
        (("materials", "steel", "eos", "cs"), "materials.steel.eos.cs"),
        (("materials", "aluminum", "porosity", "ps"), "materials.aluminum.porosity.ps"),
        (("grid", "nz"), "grid.nz"),
        (("time", "end"), "time.end"),
    ],
)
def test_missing_parameter_names_the_key(path, key):
    document = _document()
    node = document
    for part in path[:-1]:
        node = node[part]
    del node[path[-1]]
    with pytest.raises(SceneError) as info:
        scene_from_document(document)
    assert info.value.key == key


def test_unknown_top_level_key_and_unknown_scene():
    document = _document()
    document["grd"] = {}
    with pytest.raises(SceneError, match="grd"):
        scene_from_document(document)
    with pytest.raises(SceneError, match="no_such_scene"):
        load_scene("no_such_scene")


def test_invalid_toml_file_names_the_file(tmp_path):
    path = tmp_path / "broken.toml"
    path.write_text("[grid\nnr = 3\n")
    with pytest.raises(SceneError, match=r"broken\.toml"):
        load_scene(path)


# ---- materials.NAME.tension_limit -----------------------------------------------------------


def test_tension_limit_is_parsed_overridable_and_defaults_to_none():
    import math

    from hydro.solver.cell_physics.tension import default_tension_limit, tension_limit

    plain = load_scene("flyer_plate")
    assert plain.materials["steel"].tension_limit is None
    steel = plain.materials["steel"]
    assert tension_limit(steel) == default_tension_limit(steel)
    scene = load_scene("flyer_plate", {"materials.steel.tension_limit": -5.0e8,
                                       "materials.aluminum.tension_limit": "none"})
    assert scene.materials["steel"].tension_limit == -5.0e8
    assert tension_limit(scene.materials["steel"]) == -5.0e8
    assert scene.materials["aluminum"].tension_limit == -math.inf
    assert tension_limit(scene.materials["aluminum"]) == -math.inf
    assert load_scene("flyer_plate", {"materials.steel.tension_limit": 0}).materials[
        "steel"].tension_limit == 0.0  # P_min = 0: no tension at all, legal


def test_tension_limit_given_in_toml_text_round_trips(tmp_path):
    text = builtin_scene_text("flyer_plate").replace(
        "[materials.steel]", '[materials.steel]\ntension_limit = -5.0e8', 1)
    assert "tension_limit = -5.0e8" in text
    path = tmp_path / "with_limit.toml"
    path.write_text(text)
    scene = load_scene(path, {"materials.aluminum.tension_limit": "none"})
    again_path = tmp_path / "resolved.toml"
    again_path.write_text(scene.toml)
    again = load_scene(again_path)
    assert again.toml == scene.toml
    assert again.materials == scene.materials
    assert again.materials["steel"].tension_limit == -5.0e8


@pytest.mark.parametrize("value", [5.0e8, 1, "strong", True, [-1.0]])
def test_bad_tension_limit_names_the_key(value):
    with pytest.raises(SceneError) as info:
        load_scene("flyer_plate", {"materials.aluminum.tension_limit": value})
    assert info.value.key == "materials.aluminum.tension_limit"
    assert info.value.value == value
    assert "pressure ≤ 0" in info.value.reason


# ---- [solver] remap_order -------------------------------------------------------------------


def test_remap_order_defaults_to_two_and_round_trips(tmp_path):
    from hydro.scene import SolverOptions

    assert load_scene("sod_z").solver == SolverOptions(remap_order=2)
    scene = load_scene("sod_z", {"solver.remap_order": 1})
    assert scene.solver.remap_order == 1 and scene.solver.slope_factor == 0.0
    assert "[solver]\nremap_order = 1" in scene.toml
    path = tmp_path / "first_order.toml"
    path.write_text(scene.toml)
    again = load_scene(path)
    assert again.toml == scene.toml and again.solver == scene.solver


@pytest.mark.parametrize("value", [0, 3, 2.0, "2", True, [1]])
def test_bad_remap_order_names_the_key(value):
    with pytest.raises(SceneError) as info:
        load_scene("sod_z", {"solver.remap_order": value})
    assert info.value.key == "solver.remap_order"
    assert info.value.value == value
    assert "1 (donor cell" in info.value.reason


def test_unknown_solver_key_names_the_key():
    with pytest.raises(SceneError) as info:
        load_scene("sod_z", {"solver.limiter": "minmod"})
    assert info.value.key == "solver.limiter"
