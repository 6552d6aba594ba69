"""What every material model of the package must satisfy (docs/new_material_model.md).

EoS models (ideal gas, stiffened gas, Mie–Grüneisen, tabulated): at sampled states (ρ, T)
inside each model's range,

* thermodynamic consistency: the energy equation of state and the pressure obey
  (∂E/∂V)_T = T (∂P/∂T)_V − P, V = 1/ρ, i.e. −ρ² E_ρ|_T = T P_E E_T − P (finite differences);
* the sound speed is the isentropic derivative: c² = P_ρ + P P_E/ρ² against a central
  difference of P along dE = P dρ/ρ²;
* round trips: E(ρ, T(ρ, E)) = E and E(ρ, P(ρ, E)) = E;
* the point functions of `hydro.materials.eos.POINT_FUNCTIONS`, registered under the model's
  id, reached through the one dispatch.

Every model kind (each EoS, the P–α porosity, the von Mises strength) in a step: a one-
dimensional problem of that model responds linearly to a 1e-9 relative change of one of its
parameters (the 1e-6 response is 100–10,000× the 1e-9 one, within 1e-6 of the field's scale).
"""

from __future__ import annotations

import numpy as np
import pytest

from hydro import load_scene, sensitivity
from hydro.materials import MieGruneisen
from hydro.materials.parameters import IdealGas, StiffenedGas
from hydro.materials.sesame import grid_through, tabulate
from hydro.materials.tabulated_eos import TabulatedEos
from hydro.scene import scene_from_document

AL = MieGruneisen(rho0=2.771, cs=5.206e5, s=1.352, gamma0=2.274, cv=1.0e11)


def _table() -> TabulatedEos:
    rho = grid_through(AL.rho0, 2.0, 4.8, 48)
    t = grid_through(AL.t0, 0.003, 3.0, 48, geometric=True)
    return TabulatedEos(tabulate(AL, rho, t, material_id=3719))


#: (model, ρ range g/cm³, T range eV, relative tolerance of the identities)
MODELS = {
    "ideal_gas": (IdealGas(gamma=1.4, cv=1.0e11), (0.1, 10.0), (0.01, 10.0), 1e-6),
    "stiffened_gas": (StiffenedGas(gamma=4.4, p_inf=6.0e9, cv=1.0e11), (0.8, 1.2),
                      (0.01, 1.0), 1e-6),
    "mie_gruneisen": (AL, (2.2, 4.5), (0.01, 1.0), 1e-6),
    "tabulated": (_table(), (2.2, 4.5), (0.02, 1.0), 1e-4),
}


def _states(model, n=40, seed=3):
    eos, (r0, r1), (t0, t1), _ = model
    rng = np.random.default_rng(seed)
    rho = rng.uniform(r0, r1, n)
    t = np.exp(rng.uniform(np.log(t0), np.log(t1), n))
    return eos, rho, t


@pytest.mark.parametrize("name", list(MODELS))
def test_the_energy_equation_is_consistent_with_the_pressure(name):
    """−ρ² (∂E/∂ρ)_T = T (∂P/∂E)_ρ (∂E/∂T)_ρ − P, central differences of relative step 1e-5
    (truncation ~1e-10 relative, round-off ~1e-11 / 1e-5)."""
    eos, rho, t = _states(MODELS[name])
    tol = MODELS[name][3]
    e = eos.energy_from_temperature(rho, t)
    p = eos.pressure(rho, e)
    h = 1e-5
    e_rho = (eos.energy_from_temperature(rho * (1 + h), t)
             - eos.energy_from_temperature(rho * (1 - h), t)) / (2 * h * rho)
    e_t = (eos.energy_from_temperature(rho, t * (1 + h))
           - eos.energy_from_temperature(rho, t * (1 - h))) / (2 * h * t)
    de = h * np.maximum(np.abs(e), np.abs(e_t * t))
    p_e = (eos.pressure(rho, e + de) - eos.pressure(rho, e - de)) / (2 * de)
    lhs = -rho ** 2 * e_rho
    rhs = t * p_e * e_t - p
    scale = np.abs(p) + np.abs(t * p_e * e_t) + 1e-300
    np.testing.assert_array_less(np.abs(lhs - rhs) / scale, tol)


@pytest.mark.parametrize("name", list(MODELS))
def test_the_sound_speed_is_the_isentropic_derivative(name):
    eos, rho, t = _states(MODELS[name])
    tol = MODELS[name][3]
    e = eos.energy_from_temperature(rho, t)
    p = eos.pressure(rho, e)
    h = 1e-5 * rho
    c2_fd = (eos.pressure(rho + h, e + p * h / rho ** 2)
             - eos.pressure(rho - h, e - p * h / rho ** 2)) / (2 * h)
    np.testing.assert_allclose(eos.sound_speed_squared(rho, e), c2_fd, rtol=tol)


@pytest.mark.parametrize("name", list(MODELS))
def test_temperature_and_pressure_invert_to_the_energy(name):
    eos, rho, t = _states(MODELS[name])
    e = eos.energy_from_temperature(rho, t)
    scale = np.abs(e) + np.abs(eos.energy_from_temperature(rho, 2 * t) - e)
    np.testing.assert_array_less(np.abs(eos.energy_from_temperature(rho, eos.temperature(rho, e))
                                        - e) / scale, 1e-9)
    np.testing.assert_array_less(np.abs(eos.energy_from_pressure(rho, eos.pressure(rho, e))
                                        - e) / scale, 1e-9)


@pytest.mark.parametrize("name", list(MODELS))
def test_every_model_provides_the_point_functions_the_dispatch_calls(name):
    """The model's id is registered with every function of `eos.POINT_FUNCTIONS`; the one
    dispatch returns the model's own values; (P, c²) together equal P and c² alone (the same
    arithmetic, so to round-off)."""
    from hydro.materials import eos as dispatch

    model, rho, t = _states(MODELS[name])
    own = dispatch.MODELS[model.model_id]
    missing = [f for f in dispatch.POINT_FUNCTIONS if not hasattr(own, f)]
    assert not missing, (name, missing)
    params = model.pack()
    e = model.energy_from_temperature(rho, t)
    for r, x in zip(rho[:5], e[:5], strict=True):
        for f in ("pressure", "sound_speed_squared", "temperature"):
            assert getattr(dispatch, f)(model.model_id, params, r, x) == \
                getattr(own, f)(params, r, x), (name, f)
        p, c2 = dispatch.pressure_sound_speed_squared(model.model_id, params, r, x)
        assert p == pytest.approx(dispatch.pressure(model.model_id, params, r, x), rel=1e-14)
        assert c2 == pytest.approx(dispatch.sound_speed_squared(model.model_id, params, r, x),
                                   rel=1e-12)
        derivatives = dispatch.pressure_derivatives(model.model_id, params, r, x)
        assert derivatives[0] == pytest.approx(p, rel=1e-14)
    assert np.isnan(dispatch.pressure(-1, params, 1.0, 1.0))  # an unknown id: NaN


def _shock_tube(eos: dict) -> dict:
    """A planar 1-D tube of one material, a pressure jump at z = 0.5 cm, reflecting ends."""
    return {
        "name": "conformance_tube",
        "grid": {"nr": 1, "nz": 100, "r": [0.0, 0.01], "z": [0.0, 1.0], "geometry": "planar"},
        "time": {"end": 6.0e-7, "outputs": [6.0e-7], "cfl": 0.5},
        "materials": {"m": {"eos": eos}},
        "regions": [
            {"name": "high", "material": "m", "r": [0.0, 0.01], "z": [0.0, 0.5],
             "pressure": 1.0e10},
            {"name": "low", "material": "m", "r": [0.0, 0.01], "z": [0.5, 1.0]},
        ],
        "boundaries": {"r_min": "reflect", "r_max": "reflect", "z_min": "reflect",
                       "z_max": "reflect"},
    }


def _continuity(scene, key, material="m"):
    result = sensitivity(scene, key, rel_steps=(1e-9, 1e-6), material=material)
    assert 100.0 <= result.ratio[0, -1] <= 1e4, (key, result.table())
    assert result.rms[0, -1] > 0.0


@pytest.mark.parametrize(("eos", "key"), [
    ({"model": "ideal_gas", "gamma": 1.4, "cv": 1.0e11}, "materials.m.eos.gamma"),
    ({"model": "stiffened_gas", "gamma": 4.4, "p_inf": 6.0e9, "cv": 1.0e11},
     "materials.m.eos.p_inf"),
    ({"model": "mie_gruneisen", "rho0": 2.771, "cs": 5.206e5, "s": 1.352, "gamma0": 2.274,
      "cv": 1.0e11}, "materials.m.eos.gamma0"),
])
def test_every_eos_model_responds_linearly_in_the_step(eos, key):
    doc = _shock_tube(eos)
    if eos["model"] != "mie_gruneisen":  # gases: a density jump instead of a solid's pressure
        doc["regions"][0]["density"], doc["regions"][1]["density"] = 1.0, 0.125
        doc["regions"][1]["pressure"] = 1.0e9
    _continuity(scene_from_document(doc), key)


def test_the_tabulated_eos_responds_linearly_in_the_step(tmp_path):
    from hydro.materials.sesame import write_sesame

    rho = grid_through(AL.rho0, 2.0, 4.8, 48)
    t = grid_through(AL.t0, 0.003, 3.0, 48, geometric=True)
    path = tmp_path / "al.ses"
    write_sesame(path, tabulate(AL, rho, t, material_id=3719))
    doc = _shock_tube({"model": "table", "path": str(path), "material_id": 3719})
    # the steel-free tube's aluminium: perturb the high-pressure region's pressure
    _continuity(scene_from_document(doc), "regions.high.pressure")


def test_the_porosity_model_responds_linearly_in_the_step():
    _continuity(load_scene("porous_piston", {"time.end": 1.0e-6, "time.outputs": [1.0e-6]}),
                "materials.aluminum.porosity.ps", material="aluminum")


def test_the_strength_model_responds_linearly_in_the_step():
    """The elastic-plastic piston to 2 µs (ratio 1.6 at 1 µs before the viscosity limiter's
    ratios had a floor: the precursor's foot amplified round-off)."""
    scene = load_scene("elastic_plastic_piston")
    material = scene.material_names[0]
    _continuity(scene, f"materials.{material}.strength.yield_strength", material=material)
