"""Parameter validation (every ParameterError names its field), registries, packed layout."""

import math
import pickle

import numpy as np
import pytest

from hydro.materials import (
    EOS_MODELS,
    POROSITY_MODELS,
    STRENGTH_MODELS,
    IdealGas,
    Material,
    MieGruneisen,
    PAlpha,
    ParameterError,
    StiffenedGas,
    VonMises,
    layout,
)

MG = {"rho0": 2.771, "cs": 5.206e5, "s": 1.352, "gamma0": 2.274, "cv": 1.0e11}
PA = {"rho_p": 2.127, "pe": 5.421e8, "ps": 8.765e9, "n": 1.95, "ce": 2.137e5}

BAD = [
    (IdealGas, {"gamma": 1.0, "cv": 1e10}, "gamma"),
    (IdealGas, {"gamma": 1.4, "cv": 0.0}, "cv"),
    (IdealGas, {"gamma": "1.4", "cv": 1e10}, "gamma"),
    (StiffenedGas, {"gamma": 4.4, "p_inf": -1.0, "cv": 1e10}, "p_inf"),
    (StiffenedGas, {"gamma": 0.9, "p_inf": 1.0, "cv": 1e10}, "gamma"),
    (MieGruneisen, {**MG, "rho0": 0.0}, "rho0"),
    (MieGruneisen, {**MG, "rho0": -2.0}, "rho0"),
    (MieGruneisen, {**MG, "cs": 0.0}, "cs"),
    (MieGruneisen, {**MG, "cs": math.nan}, "cs"),
    (MieGruneisen, {**MG, "s": -0.1}, "s"),
    (MieGruneisen, {**MG, "gamma0": 0.0}, "gamma0"),
    (MieGruneisen, {**MG, "cv": -1.0}, "cv"),
    (MieGruneisen, {**MG, "t0": 0.0}, "t0"),
    (MieGruneisen, {**MG, "rho0": True}, "rho0"),
    (PAlpha, {**PA, "rho_p": 0.0}, "rho_p"),
    (PAlpha, {**PA, "pe": 9e9}, "pe"),  # Pe ≥ Ps
    (PAlpha, {**PA, "pe": PA["ps"]}, "pe"),
    (PAlpha, {**PA, "pe": -1.0}, "pe"),
    (PAlpha, {**PA, "ps": math.inf}, "ps"),
    (PAlpha, {**PA, "n": 0.0}, "n"),
    (PAlpha, {**PA, "n": -2.0}, "n"),
    (PAlpha, {**PA, "ce": 0.0}, "ce"),
    (VonMises, {"poisson_ratio": 0.5, "yield_strength": 1e9}, "poisson_ratio"),
    (VonMises, {"poisson_ratio": -0.1, "yield_strength": 1e9}, "poisson_ratio"),
    (VonMises, {"poisson_ratio": 0.3, "yield_strength": -1.0}, "yield_strength"),
    (VonMises, {"poisson_ratio": 0.3, "yield_strength": None}, "yield_strength"),
]


@pytest.mark.parametrize(("cls", "kwargs", "field"), BAD)
def test_parameter_error_names_field(cls, kwargs, field):
    with pytest.raises(ParameterError) as info:
        cls(**kwargs)
    err = info.value
    assert err.field == field
    assert err.value == kwargs[field] or (isinstance(err.value, float) and math.isnan(err.value))
    assert str(err) == f"{field} = {err.value!r}: {err.reason}"
    assert isinstance(err, ValueError)


BAD_MATERIALS = [
    ({"porosity": PAlpha(**{**PA, "rho_p": 2.771})}, "porosity.rho_p"),  # ρ_p = ρ0
    ({"porosity": PAlpha(**{**PA, "rho_p": 3.0})}, "porosity.rho_p"),
    ({"porosity": PAlpha(**{**PA, "ce": 5.3e5})}, "porosity.ce"),  # ce > cs
    ({"tension_limit": 1.0e8}, "tension_limit"),  # a tension limit is a pressure ≤ 0
    ({"tension_limit": math.inf}, "tension_limit"),
    ({"tension_limit": math.nan}, "tension_limit"),
    ({"tension_limit": "none"}, "tension_limit"),  # the scene's "none" is −inf on a Material
]


@pytest.mark.parametrize(("extra", "field"), BAD_MATERIALS)
def test_material_cross_constraints_name_dotted_field(extra, field):
    with pytest.raises(ParameterError) as info:
        Material("aluminum", MieGruneisen(**MG), **extra)
    assert info.value.field == field
    assert field in str(info.value)


def test_material_tension_limit_is_a_float_pressure_at_most_zero():
    assert Material("aluminum", MieGruneisen(**MG)).tension_limit is None
    assert Material("aluminum", MieGruneisen(**MG), tension_limit=-5).tension_limit == -5.0
    assert isinstance(Material("a", MieGruneisen(**MG), tension_limit=-5).tension_limit, float)
    assert Material("a", MieGruneisen(**MG), tension_limit=-math.inf).tension_limit == -math.inf


def test_material_needs_solid_for_porosity_and_strength():
    gas = IdealGas(gamma=1.4, cv=1e10)
    with pytest.raises(ParameterError) as info:
        Material("g", gas, porosity=PAlpha(**PA))
    assert info.value.field == "porosity"
    with pytest.raises(ParameterError) as info:
        Material("g", gas, strength=VonMises(0.3, 1e9))
    assert info.value.field == "strength"
    with pytest.raises(ParameterError) as info:
        Material("", gas)
    assert info.value.field == "name"
    with pytest.raises(ParameterError) as info:
        Material("g", {"model": "ideal_gas"})
    assert info.value.field == "eos"


def test_parameter_error_pickles():
    err = ParameterError("porosity.ce", 6e5, "must be ≤ cs")
    back = pickle.loads(pickle.dumps(err))
    assert (back.field, back.value, back.reason) == (err.field, err.value, err.reason)


def test_registries_map_toml_model_strings():
    assert EOS_MODELS == {
        "ideal_gas": IdealGas,
        "stiffened_gas": StiffenedGas,
        "mie_gruneisen": MieGruneisen,
    }
    assert POROSITY_MODELS == {"p_alpha": PAlpha}
    assert STRENGTH_MODELS == {"von_mises": VonMises}
    for registry in (EOS_MODELS, POROSITY_MODELS, STRENGTH_MODELS):
        for name, cls in registry.items():
            assert cls.model == name


def test_reference_density_and_packs():
    solid = MieGruneisen(**MG)
    assert solid.t0 == 0.025693
    dense = Material("al", solid)
    porous = Material("al", solid, porosity=PAlpha(**PA))
    gas = Material("air", IdealGas(gamma=1.4, cv=7.2e10))
    assert dense.reference_density == MG["rho0"]
    assert porous.reference_density == PA["rho_p"]
    assert gas.reference_density is None
    assert porous.initial_alpha == pytest.approx(MG["rho0"] / PA["rho_p"], rel=1e-12)
    assert dense.porosity_id == layout.NO_POROSITY and porous.porosity_id == layout.P_ALPHA
    assert dense.strength_id == layout.NO_STRENGTH
    ep = porous.eos_params
    assert ep.dtype == np.float64 and ep.shape == (layout.EOS_NPARAM,)
    assert ep[layout.MG_RHO0] == MG["rho0"] and ep[layout.MG_CS] == MG["cs"]
    assert ep[layout.MG_K0] == pytest.approx(MG["rho0"] * MG["cs"] ** 2, rel=1e-12)
    assert 1 - MG["s"] * ep[layout.MG_MU_CAP] == pytest.approx(layout.MG_CAP_MARGIN)
    pp = porous.porosity_params
    assert pp.shape == (layout.POR_NPARAM,)
    assert pp[layout.PA_ALPHA0] == porous.initial_alpha
    assert (pp[layout.PA_PE], pp[layout.PA_PS], pp[layout.PA_N], pp[layout.PA_CE]) == (
        PA["pe"], PA["ps"], PA["n"], PA["ce"])
    assert not dense.porosity_params.any()
    assert dense.strength_params.shape == (layout.STR_NPARAM,)


def test_parameters_are_frozen_and_coerced_to_float():
    m = MieGruneisen(rho0=3, cs=5, s=1, gamma0=2, cv=1)
    assert isinstance(m.rho0, float)
    with pytest.raises(AttributeError):
        m.rho0 = 2.0  # type: ignore[misc]
