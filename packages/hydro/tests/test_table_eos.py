"""Tabulated EoS: the F(ρ, T) interpolant, the e → T inversion, the Sesame reader/writer.

Numbers asserted are the ones the mathematics fixes: the biquintic Hermite interpolant
reproduces a polynomial of degree ≤ 5 in each variable exactly; P = ρ² ∂F/∂ρ and
E = F − T ∂F/∂T hold for the interpolant itself (checked against central differences of F̃,
whose error is O(δ²)); the interpolation error of a smooth table falls like h⁵ or faster
(quintic Hermite, nodal derivatives from 7-node stencils); the inversion returns the root to
round-off; a written file reads back to the 16 digits E22.15 holds.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from hydro.materials import (
    Material,
    MieGruneisen,
    PAlpha,
    SesameError,
    TableRangeError,
    TabulatedEos,
    read_sesame,
    tabulate,
    write_sesame,
)
from hydro.materials import layout as L
from hydro.materials import tabulated as tab
from hydro.materials.sesame import EV_PER_KELVIN, SesameTable, grid_through
from hydro.scene import SceneError, load_scene

AL = MieGruneisen(rho0=2.771, cs=5.206e5, s=1.352, gamma0=2.274, cv=1.0e11)


def _table(n: int, lo: float = 2.0, hi: float = 4.8, t_lo: float = 0.01, t_hi: float = 1.0):
    """Aluminium on n × n nodes; ρ0 is a node with ≥ 7 nodes on each side for n ≥ 24, so the
    kink of the reference curve at ρ0 stays out of the derivative stencils (`table_build`)."""
    rho = grid_through(AL.rho0, lo, hi, n)
    return TabulatedEos(tabulate(AL, rho, np.geomspace(t_lo, t_hi, n), material_id=3719))


@pytest.fixture(scope="module")
def al16() -> TabulatedEos:
    return _table(24)


def _samples(n: int = 200, seed: int = 7) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    return rng.uniform(2.05, 4.75, n), np.exp(rng.uniform(math.log(0.012), math.log(0.95), n))


def test_interpolant_reproduces_a_biquintic_polynomial_exactly():
    x = np.array([1.0, 1.7, 3.0])
    y = np.array([0.5, 1.0, 2.2, 2.5])

    def f(r, t):  # degree 5 in each variable; derivatives in the nodal order of `tabulated`
        return np.array([r**5 * t**2 + r * t**5, 2 * r**5 * t + 5 * r * t**4,
                         2 * r**5 + 20 * r * t**3, 5 * r**4 * t**2 + t**5,
                         10 * r**4 * t + 5 * t**4, 10 * r**4 + 20 * t**3,
                         20 * r**3 * t**2, 40 * r**3 * t, 40 * r**3])

    packed = np.zeros(L.EOS_NPARAM + x.size + y.size + 9 * x.size * y.size)
    packed[L.TB_NR], packed[L.TB_NT] = x.size, y.size
    packed[L.EOS_NPARAM:L.EOS_NPARAM + x.size] = x
    packed[L.EOS_NPARAM + x.size:L.EOS_NPARAM + x.size + y.size] = y
    packed[L.EOS_NPARAM + x.size + y.size:] = np.array([[f(r, t) for r in x] for t in y]).ravel()
    for r, t in [(1.2, 0.7), (2.9, 2.4), (1.7, 1.6), (2.2, 1.0)]:
        got = tab.free_energy(packed, r, t)
        want = f(r, t)
        # F, F_ρ, F_T, F_ρρ, F_ρT, F_TT
        np.testing.assert_allclose(got, want[[0, 3, 1, 6, 4, 2]], rtol=1e-12)


def test_pressure_and_energy_are_the_free_energy_derivatives(al16):
    """P = ρ² ∂F̃/∂ρ and E = F̃ − T ∂F̃/∂T for the interpolant (central differences, δ = 1e-4
    of a cell: truncation ~1e-8 of the derivative), at points inside cells."""
    rho, t = _samples(40)
    for r, temp in zip(rho, t, strict=True):
        dr, dt = 1e-5, 1e-6 * temp
        f, fr, ft, _, _, _ = al16.free_energy(r, temp)
        dfdr = (al16.free_energy(r + dr, temp)[0] - al16.free_energy(r - dr, temp)[0]) / (2 * dr)
        dfdt = (al16.free_energy(r, temp + dt)[0] - al16.free_energy(r, temp - dt)[0]) / (2 * dt)
        e = float(al16.energy_from_temperature(r, temp))
        p = float(al16.pressure(r, e))
        assert p == pytest.approx(r * r * dfdr, rel=1e-6, abs=1e-6 * AL.bulk_modulus)
        assert e == pytest.approx(f - temp * dfdt, rel=1e-6, abs=1e-6 * AL.cs**2)
        assert fr == pytest.approx(dfdr, rel=1e-6, abs=1e-6 * AL.bulk_modulus / r**2)
        assert ft == pytest.approx(dfdt, rel=1e-6, abs=1e-6 * AL.cv)


def test_sound_speed_is_the_isentropic_derivative(al16):
    """c² = ∂P/∂ρ|_E + P/ρ² ∂P/∂E|_ρ of the tabulated P(ρ, E) (central differences)."""
    rho, t = _samples(20, seed=3)
    for r, temp in zip(rho, t, strict=True):
        e = float(al16.energy_from_temperature(r, temp))
        p = float(al16.pressure(r, e))
        dr, de = 1e-5, 1e-5 * AL.cs**2
        p_r = (al16.pressure(r + dr, e) - al16.pressure(r - dr, e)) / (2 * dr)
        p_e = (al16.pressure(r, e + de) - al16.pressure(r, e - de)) / (2 * de)
        c2 = float(al16.sound_speed_squared(r, e))
        assert c2 == pytest.approx(p_r + p * p_e / r**2, rel=1e-6)


def test_interpolation_error_falls_at_fifth_order_or_faster():
    rho, t = _samples(300, seed=11)
    e = AL.energy_from_temperature(rho, t)
    errors = []
    for n in (24, 48):
        eos = _table(n)
        errors.append((np.abs(eos.pressure(rho, e) - AL.pressure(rho, e)).max(),
                       np.abs(eos.energy_from_temperature(rho, t) - e).max()))
    (p1, e1), (p2, e2) = errors
    assert math.log2(p1 / p2) >= 4.5
    assert math.log2(e1 / e2) >= 4.5


def test_grid_through_puts_the_reference_state_on_a_node():
    rho = grid_through(AL.rho0, 2.0, 4.8, 24)
    t = grid_through(AL.t0, 0.003, 3.0, 24, geometric=True)
    assert AL.rho0 in rho and AL.t0 in t
    assert rho[0] <= 2.0 and rho[-1] >= 4.8 and t[0] <= 0.003 * (1 + 1e-12)
    np.testing.assert_allclose(np.diff(np.log(t)), np.log(t[1] / t[0]), rtol=1e-9)
    eos = TabulatedEos(tabulate(AL, rho, t))
    # the reference state (ρ0, E = 0) is a node: P = 0 to round-off (~1e-16 of K0)
    assert abs(float(eos.pressure(AL.rho0, 0.0))) < 1e-14 * AL.bulk_modulus


def test_consistency_measures_a_tables_own_inconsistency(al16):
    """P made inconsistent with E by a factor 1 + ε above the first isotherm: the measure
    sees ~ε (relative to max |P|); the consistent table's measure is its differentiation
    error, far below."""
    table = al16.table
    eps = 1e-3
    p = table.p.copy()
    p[1:] *= 1.0 + eps
    bad = TabulatedEos(SesameTable(1, table.rho, table.t, p, table.e))
    assert bad.consistency() > 0.1 * eps
    assert al16.consistency() < 0.01 * bad.consistency()


def test_pressure_and_sound_speed_are_continuous_across_a_density_node(al16):
    """The two cells beside a node give the same P and c² there (F̃ ∈ C²): the one-sided
    increments of P agree (P ≈ 1 dyne/cm² of round-off against 4e4 per side)."""
    r_node = al16.table.rho[9]
    e = float(AL.energy_from_temperature(r_node, 0.1))
    d = 1e-7
    below, at, above = (float(al16.pressure(r_node + k * d, e)) for k in (-1, 0, 1))
    assert above - at == pytest.approx(at - below, rel=1e-3)
    c2 = [float(al16.sound_speed_squared(r_node + k * 1e-12, e)) for k in (-1, 1)]
    assert c2[0] == pytest.approx(c2[1], rel=1e-9)


def test_monotone_where_the_data_are(al16):
    """Mie–Grüneisen aluminium: P increases with ρ at fixed T and E with T at fixed ρ (data
    monotone); the interpolant keeps it on a sampling 20 × finer than the table."""
    rho = np.linspace(2.0, 4.8, 300)
    t = np.geomspace(0.01, 1.0, 300)
    for temp in t[::30]:
        e = al16.energy_from_temperature(rho, temp)
        assert np.all(np.diff(al16.pressure(rho, e)) > 0.0)
    for r in rho[::30]:
        assert np.all(np.diff(al16.energy_from_temperature(r, t)) > 0.0)


def test_temperature_inversion_returns_the_root_to_round_off(al16):
    rho, t = _samples(100, seed=5)
    e = al16.energy_from_temperature(rho, t)
    # to the round-off of Ẽ = F̃ − T F̃_T: F̃_T sums terms ~|F|/h_T ≈ 1e13 erg/(g eV), so Ẽ
    # carries ~3e-3 erg/g of noise, which is 3e-14 eV of T at C_v = 1e11 erg/(g eV)
    np.testing.assert_allclose(al16.temperature(rho, e), t, rtol=0.0, atol=1e-13)
    # on a node of the T grid the neighbouring intervals agree: continuous across it
    r = 3.1
    t_node = al16.table.t[7]
    e_node = float(al16.energy_from_temperature(r, t_node))
    de = 1e-9 * abs(e_node)
    below, at, above = (float(al16.temperature(r, e_node + k * de)) for k in (-1, 0, 1))
    assert at == pytest.approx(t_node, rel=1e-14)
    cv = -t_node * al16.free_energy(r, t_node)[5]
    assert above - at == pytest.approx(de / cv, rel=1e-4)
    assert at - below == pytest.approx(de / cv, rel=1e-4)


def test_energy_from_pressure_inverts_pressure(al16):
    rho, t = _samples(50, seed=9)
    e = al16.energy_from_temperature(rho, t)
    p = al16.pressure(rho, e)
    np.testing.assert_allclose(al16.energy_from_pressure(rho, p), e, rtol=1e-11,
                               atol=1e-12 * AL.cs**2)


def test_sesame_round_trip_keeps_the_digits_of_the_format(tmp_path, al16):
    table = al16.table
    write_sesame(tmp_path / "al.ses", table)
    back = read_sesame(tmp_path / "al.ses", 3719)
    assert back.material_id == 3719
    # E22.15: 16 significant digits (5e-16 relative), plus one rounding of each unit factor
    for name in ("rho", "t", "p", "e"):
        np.testing.assert_allclose(getattr(back, name), getattr(table, name), rtol=2e-15,
                                   atol=0.0)
    assert back.rho0 == pytest.approx(AL.rho0, rel=1e-15)
    assert back.k0 == pytest.approx(AL.bulk_modulus, rel=2e-15)
    assert back.t0 == pytest.approx(AL.t0, rel=2e-15)


def test_sesame_reader_units_and_ordering(tmp_path):
    """A hand-written 2 × 2 table in the format's units (K, GPa, MJ/kg), T-major."""
    words = [2, 2, 1.0, 2.0, 300.0, 600.0, 1.0, 2.0, 3.0, 4.0, 10.0, 20.0, 30.0, 40.0]
    lines = [" 0   7000   301       14   r"]
    lines += ["".join(f"{w:22.15E}" for w in words[k:k + 5]) for k in range(0, 14, 5)]
    (tmp_path / "t.ses").write_text("\n".join(lines) + "\n 2\n")
    table = read_sesame(tmp_path / "t.ses")
    assert table.material_id == 7000
    np.testing.assert_allclose(table.t, [300.0 * EV_PER_KELVIN, 600.0 * EV_PER_KELVIN])
    # P[j, i] at (ρ_i, T_j): the second value is ρ = 2 at T = 300 K
    np.testing.assert_array_equal(table.p, [[1.0e10, 2.0e10], [3.0e10, 4.0e10]])
    np.testing.assert_array_equal(table.e, [[1.0e11, 2.0e11], [3.0e11, 4.0e11]])
    assert table.rho0 is None


def _write_lines(path, lines):
    path.write_text("\n".join(lines) + "\n")
    return path


def test_malformed_files_name_the_line_and_the_record(tmp_path, al16):
    write_sesame(tmp_path / "al.ses", al16.table)
    lines = (tmp_path / "al.ses").read_text().splitlines()
    bad = list(lines)
    bad[5] = bad[5][:30] + "x.xxxxxxxxxxxxxxxE+00" + bad[5][51:]
    with pytest.raises(SesameError, match=r"line 6: word 2 of table 301 is not a number"):
        read_sesame(_write_lines(tmp_path / "bad.ses", bad))
    with pytest.raises(SesameError, match=r"table 301 ends early"):
        read_sesame(_write_lines(tmp_path / "short.ses", lines[:20]))
    head = list(lines)
    head[0] = " 0 banana"
    with pytest.raises(SesameError, match=r"line 1: not a record header"):
        read_sesame(_write_lines(tmp_path / "head.ses", head))
    with pytest.raises(SesameError, match=r"no 201 or 301 table of material 42"):
        read_sesame(tmp_path / "al.ses", 42)


def test_unknown_table_id_and_missing_301(tmp_path):
    lines = [" 0   7000  1234        2   r", "".join(f"{w:22.15E}" for w in (1.0, 2.0))]
    with pytest.raises(SesameError, match=r"line 1: unknown table id 1234"):
        read_sesame(_write_lines(tmp_path / "u.ses", lines))
    lines = [" 0   7000   201        5   r", "".join(f"{w:22.15E}" for w in (13, 27, 2.7, 76, 298))]
    with pytest.raises(SesameError, match=r"material 7000 has no 301 table \(tables \[201\]\)"):
        read_sesame(_write_lines(tmp_path / "m.ses", lines))


def test_outside_the_table_kernels_continue_and_python_names_the_error(al16):
    """Kernels continue beyond the table (finite, continuous at the edge: a trial state of an
    iteration must not be NaN); `check`, which the solver's end-of-step check calls for a
    material that is present, names the material, the variable and the value."""
    hi = al16.table.rho[-1]
    e = float(AL.energy_from_temperature(hi, 0.1))
    p_edge = float(al16.pressure(hi, e))
    p, dp_drho, _ = (float(x) for x in tab.pressure_derivatives(al16.packed, hi + 0.1, e))
    assert p == pytest.approx(p_edge + 0.1 * dp_drho, rel=1e-12)
    assert math.isnan(al16.temperature(hi + 0.1, e))
    with pytest.raises(TableRangeError, match=r"material 'aluminum': density 5 g/cm³ outside "
                                              r"its table \[1\.9"):
        al16.check("aluminum", 5.0, e)
    with pytest.raises(TableRangeError, match=r"material 'aluminum': specific energy \(at "
                                              r"density 3 g/cm³\) 1e\+14 erg/g outside"):
        al16.check("aluminum", 3.0, 1e14)
    al16.check("aluminum", 3.0, -1e11)  # below the first isotherm: the cold continuation


def test_a_table_is_a_solid_under_p_alpha(al16):
    """The 201 record gives ρ0 and K0, so P–α packs the same parameters as for the analytic
    aluminium (cs = √(K0/ρ0) to round-off)."""
    por = PAlpha(rho_p=2.127, pe=5.421e8, ps=8.765e9, n=1.95, ce=2.137e5)
    tabulated = Material("aluminum", al16, porosity=por)
    analytic = Material("aluminum", AL, porosity=por)
    np.testing.assert_allclose(tabulated.porosity_params, analytic.porosity_params, rtol=1e-15)
    assert tabulated.eos.reference_density == AL.rho0
    no_ref = TabulatedEos(SesameTable(1, al16.table.rho, al16.table.t, al16.table.p,
                                      al16.table.e))
    with pytest.raises(ValueError, match="needs a solid EoS"):
        Material("aluminum", no_ref, porosity=por)


def test_scene_key_resolves_relative_paths_against_the_scene_file(tmp_path, al16):
    write_sesame(tmp_path / "al.ses", al16.table)
    scene = tmp_path / "s.toml"
    scene.write_text("""
[grid]
nr = 1
nz = 4
r = [0.0, 0.1]
z = [0.0, 1.0]
geometry = "planar"
[time]
end = 1e-7
[materials.aluminum]
eos = { model = "table", path = "al.ses", material_id = 3719 }
[[regions]]
name = "block"
material = "aluminum"
r = [0.0, 0.1]
z = [0.0, 1.0]
""")
    loaded = load_scene(scene)
    eos = loaded.materials["aluminum"].eos
    assert isinstance(eos, TabulatedEos) and eos.material_id == 3719
    scene.write_text(scene.read_text().replace('"al.ses"', '"missing.ses"'))
    with pytest.raises(SceneError, match=r"materials\.aluminum\.eos\.path.*cannot be read"):
        load_scene(scene)


def test_cold_continuation_is_continuous_and_mie_gruneisen(al16):
    """Below the first isotherm P = P_0 + Γρ_0 (E − E_0): P and c² continuous at the edge,
    ∂P/∂E = Γ0 ρ0 as for the analytic aluminium (P linear in E there), c² the isentropic
    derivative of the continued P."""
    # off the nodes: across a node the interpolant's third ρ-derivative jumps (ρ0 carries the
    # reference curve's kink), which central differences do not resolve
    for r in (2.2, 2.75, 3.4):
        e0 = float(al16.energy_from_temperature(r, al16.table.t[0]))
        de = 1e-6 * AL.cs**2  # P carries ~1 dyne/cm² of round-off (through the inverted T)
        p_in, p_out = al16.pressure(r, e0 + de), al16.pressure(r, e0 - de)
        # Γρ_0 = Γ0 ρ0 to the table's accuracy (a few 1e-5 at 24 nodes near the density edge)
        assert p_in - p_out == pytest.approx(2 * de * AL.gamma0 * AL.rho0, rel=1e-3)
        # c² is continuous (not smooth) there: the sides differ by O(δE/cs²)
        tiny = 1e-12 * AL.cs**2
        c_in = al16.sound_speed_squared(r, e0 + tiny)
        c_out = al16.sound_speed_squared(r, e0 - tiny)
        assert c_in == pytest.approx(c_out, rel=1e-10)
        e = e0 - 0.3 * AL.cs**2  # far below: T < 0 for the analytic model
        assert math.isnan(al16.temperature(r, e))
        dr, dd = 1e-5, 1e-5 * AL.cs**2
        p_r = (al16.pressure(r + dr, e) - al16.pressure(r - dr, e)) / (2 * dr)
        p_e = (al16.pressure(r, e + dd) - al16.pressure(r, e - dd)) / (2 * dd)
        p = float(al16.pressure(r, e))
        assert al16.sound_speed_squared(r, e) == pytest.approx(p_r + p * p_e / r**2, rel=1e-6)
