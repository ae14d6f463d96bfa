"""Viscoelastic membranes: equilibrium network plus Maxwell branches (issue 16)."""

import math

import casadi as ca
import numpy as np
import pytest

import membrane as m
from gyromembrane.units import UnitError

NH = m.NeoHookean()


def _visco(moduli, times, equilibrium=None):
    return m.ViscoelasticMaterial(equilibrium=equilibrium or m.Gent(Jm=138.8),
                                  branches=[(NH, g, t) for g, t in zip(moduli, times, strict=True)])


def test_zhao_koh_suo_evolution_law():
    # Zhao, Koh & Suo (2011): dxi/dt = xi/(6 tau) ((lam/xi)^2 - (xi/lam)^4) for a
    # neo-Hookean branch; ours comes from the branch energy by AD.
    v = _visco([1.3], [2.5])
    lam, xi = ca.SX.sym("lam"), ca.SX.sym("xi", 1)
    f = ca.Function("f", [lam, xi], [v.flow_rates(lam, xi, [2.5])[0]])
    for a, b in [(2.0, 1.2), (1.5, 1.9), (3.1, 3.1)]:
        expected = b / (6 * 2.5) * ((a / b) ** 2 - (b / a) ** 4)
        assert float(f(a, b)) == pytest.approx(expected, rel=1e-12, abs=1e-15)


def test_zero_branch_moduli_equal_elastic_exactly():
    eq = m.Gent(Jm=138.8)
    vmem = m.CircularMembrane(_visco([0.0, 0.0], [3.0, 30.0], eq), chi=1.0, eta=0.1)
    emem = m.CircularMembrane(eq, chi=1.0, eta=0.1)
    rng = np.random.default_rng(1)
    for lam, rate, x1, x2, phi in rng.uniform([1.1, -1, 0.5, 0.5, 0], [4, 1, 3, 3, 0.4],
                                              (20, 5)):
        fv = np.asarray(vmem.ode([lam, rate, x1, x2], phi)).ravel()
        fe = np.asarray(emem.ode([lam, rate], phi)).ravel()
        assert fv[0] == fe[0] and fv[1] == fe[1]  # bitwise
    assert m.equilibria(vmem, 0.3) == m.equilibria(emem, 0.3)
    assert m.equilibria(vmem, 0.3, response="instantaneous") == m.equilibria(emem, 0.3)
    rv, re_ = m.simulate(vmem, 0.3, 30.0), m.simulate(emem, 0.3, 30.0)
    np.testing.assert_allclose(rv.stretch, re_.stretch, rtol=0, atol=1e-7)


def test_infinite_times_instantaneous_equals_summed_moduli():
    # neo-Hookean network + neo-Hookean branches that never relax, from the virgin
    # state xi = 1: the elastic neo-Hookean of modulus 1 + sum m_b (Mooney-Rivlin xi2 = 0)
    moduli = [2.0, 0.75]
    v = _visco(moduli, [math.inf, math.inf], NH)
    total = 1 + sum(moduli)
    summed = m.MooneyRivlin(xi1=total / 2, xi2=0.0, strict=False)
    vmem = m.CircularMembrane(v, chi=1.5)
    inst = vmem.instantaneous(1.0)
    emem = m.CircularMembrane(summed, chi=1.5)
    for phi in (0.0, 0.25, 0.5):
        a = [e.stretch for e in m.equilibria(inst, phi)]
        b = [e.stretch for e in m.equilibria(emem, phi)]
        np.testing.assert_allclose(a, b, rtol=1e-12)
    x0 = [1.0, 0.0, 1.0, 1.0]
    rv = m.simulate(vmem, 0.4, 20.0, x0=x0)
    re_ = m.simulate(emem, 0.4, 20.0, x0=x0[:2])
    np.testing.assert_allclose(rv.stretch, re_.stretch, atol=1e-7)
    np.testing.assert_array_equal(rv.inelastic, 1.0)
    assert v.instantaneous_modulus == pytest.approx(total, rel=1e-12)


def test_long_term_equilibrium_is_the_equilibrium_network():
    eq = m.Gent(Jm=138.8)
    vmem = m.CircularMembrane(_visco([3.0, 1.0], [5.0, 40.0], eq), chi=1.0)
    emem = vmem.long_term()
    assert emem.material == eq
    assert m.equilibria(vmem, 0.3) == m.equilibria(m.CircularMembrane(eq, chi=1.0), 0.3)
    assert m.folds(vmem) == m.folds(emem)
    # the instantaneous membrane is much stiffer: a smaller stretch at the same voltage
    inst = m.equilibria(vmem, 0.3, response="instantaneous")[0].stretch
    assert inst < m.equilibria(vmem, 0.3)[0].stretch


@pytest.mark.parametrize("phi", [0.2, lambda tau: 0.3 * min(tau / 50.0, 1.0)])
def test_dissipation_nonnegative_and_energy_balance(phi):
    vmem = m.CircularMembrane(_visco([2.0, 1.0], [3.0, 20.0]), chi=1.0, damping=0.3)
    res = m.simulate(vmem, phi, 120.0, n_points=6001)
    assert res.dissipation.min() >= 0.0  # second law along the path
    assert res.dissipation.max() > 0.0
    # dE/dtau = -D - c lam'^2 - 2 phi phi' lam^4 (the voltage does work when it changes)
    dphi = np.gradient(res.phi, res.t)
    power = res.dissipation + vmem.damping * res.rate**2 + 2 * res.phi * dphi * res.stretch**4
    lost = np.concatenate([[0.0], np.cumsum(0.5 * (power[1:] + power[:-1]) * np.diff(res.t))])
    drift = res.energy[0] - res.energy - lost
    assert np.max(np.abs(drift)) < 2e-3 * np.max(np.abs(lost))


def test_creep_approaches_long_term_with_the_slowest_time_constant():
    vmem = m.CircularMembrane(_visco([2.0, 1.0], [4.0, 40.0]), chi=1.0, damping=8.0)
    phi = 0.12
    target = m.equilibria(vmem, phi)[0]
    res = m.simulate(vmem, phi, 1500.0, n_points=3001)
    assert res.stretch[-1] == pytest.approx(target.stretch, abs=1e-4)
    np.testing.assert_allclose(res.inelastic[:, -1], target.stretch, atol=2e-4)
    # late-time decay rate of lam_inf - lam: the slowest pole of the linearisation
    late = (res.t > 400) & (res.t < 1000)
    slope = np.polyfit(res.t[late], np.log(target.stretch - res.stretch[late]), 1)[0]
    poles = m.linearize(vmem, target).poles()
    slowest = max(p.real for p in poles if abs(p.imag) < 1e-12)
    assert slope == pytest.approx(slowest, rel=0.02)
    # which is slower than the slowest relaxation time itself (creep retardation)
    assert -1 / slowest > 40.0


def test_lti_states_and_natural_frequency():
    vmem = m.CircularMembrane(_visco([2.0], [50.0]), chi=1.0)
    eq = m.equilibria(vmem, 0.2)[0]
    sys = m.linearize(vmem, eq)
    assert sys.state_labels == ["stretch", "rate", "inelastic_1"]
    assert sys.output_labels == ["stretch", "rate"]
    nl = m.to_nlsys(vmem)
    assert nl.nstates == 3 and nl.noutputs == 2
    # vibration is fast against the relaxation: the instantaneous stiffness
    w = m.natural_frequency(vmem, eq)
    inst = vmem.instantaneous(eq.stretch)
    k = float(inst.stiffness(eq.stretch, 0.2))
    assert w == pytest.approx(math.sqrt(k), rel=1e-12)
    assert w > m.natural_frequency(vmem.long_term(), eq)


def test_vhb_preset_and_seconds():
    v = m.VHB4910_VISCOELASTIC
    assert v.n_branches == 3
    # Wang et al. (2016): G_eq = 15.36 kPa, G_neq = 26.06, 26.53, 10.83 kPa
    assert v.instantaneous_modulus * m.VHB4910_G_EQ == pytest.approx(78.78e3, rel=1e-12)
    with pytest.raises(UnitError, match="relaxation time"):
        _ = m.CircularMembrane(v, chi=1.0).relaxation_times
    mem = m.CircularMembrane.from_physical(v, m.VHB4910_G_EQ, m.VHB4910.permittivity,
                                           m.VHB4910.density, 1e-3, 6.35e-3, prestretch=2.0)
    taus = np.array(mem.relaxation_times) * mem.scales.time
    np.testing.assert_allclose(taus, [0.6074, 6.56, 61.25], rtol=1e-12)
    np.testing.assert_allclose(mem.rest_state(), [2.0, 0.0, 2.0, 2.0, 2.0], rtol=1e-12)


@pytest.mark.parametrize("branches, error, match", [
    ([(NH, -1.0, 1.0)], ValueError, "modulus"),
    ([(NH, 1.0, 0.0)], ValueError, "time must be positive"),
    ([(NH, 1.0, float("nan"))], ValueError, "time must be positive"),
    ([(NH, 1.0, "1 s")], TypeError, "time must be a real number"),
    ([(m.Gent(), 1.0, 1.0)], ValueError, "no lock-up"),
    ([(NH,)], TypeError, "branches\\[0\\]"),
    ([("nh", 1.0)], TypeError, "must be a Material"),
    (5, TypeError, "sequence"),
])
def test_bad_branches(branches, error, match):
    with pytest.raises(error, match=match):
        m.ViscoelasticMaterial(equilibrium=NH, branches=branches)


@pytest.mark.parametrize("kwargs, error, match", [
    ({"equilibrium": "gent"}, TypeError, "equilibrium must be"),
    ({"equilibrium": _visco([1.0], [1.0])}, TypeError, "equilibrium must be"),
])
def test_bad_equilibrium(kwargs, error, match):
    with pytest.raises(error, match=match):
        m.ViscoelasticMaterial(**kwargs)


def test_bad_viscoelastic_state():
    vmem = m.CircularMembrane(_visco([1.0], [1.0]), chi=1.0)
    with pytest.raises(ValueError, match="x0 must be 3 finite numbers"):
        m.simulate(vmem, 0.1, 1.0, x0=[1.3, 0.0])
    with pytest.raises(ValueError, match="inelastic stretches must be positive"):
        m.simulate(vmem, 0.1, 1.0, x0=[1.3, 0.0, -1.0])
    with pytest.raises(ValueError, match="one per branch"):
        vmem.material.instantaneous([1.0, 1.0])
    with pytest.raises(ValueError, match="response"):
        m.equilibria(vmem, 0.1, response="glassy")


def test_pickle_roundtrip():
    import pickle

    mem = m.CircularMembrane.from_physical(
        m.VHB4910_VISCOELASTIC, m.VHB4910_G_EQ, m.VHB4910.permittivity, m.VHB4910.density,
        1e-3, 6.35e-3, prestretch=2.0)
    back = pickle.loads(pickle.dumps(mem))
    assert back.relaxation_times == mem.relaxation_times
    assert m.simulate(back, 0.1, 5.0).inelastic.shape == (3, 1001)


@pytest.mark.slow
def test_creep_aware_optimal_move():
    vmem = m.CircularMembrane(_visco([1.0], [3.0]), chi=1.0)
    eq = m.equilibria(vmem, 0.0)[0]
    T = 2 * math.pi / m.natural_frequency(vmem, eq)
    res = m.optimal_voltage(vmem, eq, 1.45, T=T, transcription=m.DirectCollocation(N=24))
    assert res.success
    assert res.terminal_error < 1e-4  # CVODES re-simulation with the inelastic states
    # the voltage that holds lam_t at T is above the long-term one: branches still loaded
    assert res.target_phi > m.equilibrium_voltage(vmem, 1.45)


@pytest.mark.parametrize(("viscoelastic", "inelastic", "error", "match"), [
    ("not a material", (1.0,), TypeError, "viscoelastic must be a ViscoelasticMaterial"),
    (None, (1.0, 1.0), ValueError, "inelastic needs 1 values"),
    (None, 1.0, ValueError, "inelastic needs 1 values"),
    (None, (0.0,), ValueError, "inelastic"),
    (None, (float("nan"),), ValueError, "inelastic"),
])
def test_instantaneous_material_checks_its_own_input(viscoelastic, inelastic, error, match):
    v = m.ViscoelasticMaterial(equilibrium=m.NeoHookean(), branches=[(m.NeoHookean(), 1.0, 2.0)])
    with pytest.raises(error, match=match):
        m.InstantaneousMaterial(v if viscoelastic is None else viscoelastic, inelastic)
