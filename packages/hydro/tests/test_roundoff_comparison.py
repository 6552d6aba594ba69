"""The comparisons of stored scenes with generated ones survive last-bit differences.

A stored scene TOML was written on another CPU: every float it holds may be one or a few units
in the last place away from what this machine computes. Each stored scene, moved by ±1 and ±8
ulps, must still match its generator, and a relative change of 1e-9 (a real change of the
scene) must not.
"""

import dataclasses

import pytest

from hydro import load_scene
from hydro.scene.loader import scene_from_document
from hydro.scenes import acoustic_pulse, sedov_cylindrical, sedov_spherical

GENERATED = {
    "acoustic_pulse": lambda: acoustic_pulse.document(acoustic_pulse.DEFAULT_NZ),
    "sedov_spherical": sedov_spherical.document,
    "sedov_cylindrical": sedov_cylindrical.document,
}


@pytest.mark.parametrize("name", sorted(GENERATED))
@pytest.mark.parametrize("ulps", [-8, -1, 1, 8])
def test_stored_scene_moved_by_ulps_still_matches(name, ulps, shift_tree_floats, close_tree):
    stored = load_scene(name)
    moved = shift_tree_floats(stored, ulps)
    assert moved.regions != stored.regions  # the shift did move the stored floats
    assert close_tree(moved, scene_from_document(GENERATED[name]())) is None


@pytest.mark.parametrize("name", sorted(GENERATED))
def test_a_real_change_of_the_scene_is_caught(name, close_tree):
    stored = load_scene(name)
    last = stored.regions[-1]
    moved = dataclasses.replace(last, z=(last.z[0], last.z[1] * (1 + 1e-9)))
    changed = dataclasses.replace(stored, regions=(*stored.regions[:-1], moved))
    found = close_tree(changed, scene_from_document(GENERATED[name]()))
    assert found is not None and found.startswith(f".regions[{len(stored.regions) - 1}].z")
