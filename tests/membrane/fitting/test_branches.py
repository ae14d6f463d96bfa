"""Fitting Maxwell branches to relaxation and creep data (issue 16)."""

import numpy as np
import pytest

import membrane as m
from gyromembrane.units import seconds

NH = m.NeoHookean()
TRUE = m.ViscoelasticMaterial(equilibrium=m.Gent(Jm=138.8),
                              branches=[(NH, 1.7, 0.6), (NH, 1.2, 6.5)])
GUESS = m.ViscoelasticMaterial(equilibrium=m.Gent(Jm=138.8),
                               branches=[(NH, 1.0, 0.2), (NH, 1.0, 20.0)])
T = np.r_[0.0, np.logspace(-2, 2, 80)]


def test_relaxation_stress_limits():
    s = m.relaxation_stress(TRUE, [0.0, 1e6], 1.8)
    inst = 0.5 * float(TRUE.instantaneous(1.0).material_function(1.8))
    long = 0.5 * float(TRUE.equilibrium.material_function(1.8))
    assert s[0] == pytest.approx(inst, rel=1e-9)
    assert s[1] == pytest.approx(long, rel=1e-9)


def test_relaxation_recovers_branches_noise_free():
    data = m.relaxation_stress(TRUE, T, 1.8)
    f = m.fit_relaxation(GUESS, T, data, 1.8)
    assert f.success
    np.testing.assert_allclose(f.moduli, [1.7, 1.2], rtol=1e-5)
    np.testing.assert_allclose(f.times, [0.6, 6.5], rtol=1e-5)
    assert f.rms < 1e-8
    assert GUESS.moduli == (1.0, 1.0)  # the template is untouched


def test_relaxation_standard_errors_cover_the_truth():
    rng = np.random.default_rng(7)
    clean = m.relaxation_stress(TRUE, T, 1.8)
    noisy = clean + rng.normal(0.0, 0.01, T.size)
    f = m.fit_relaxation(GUESS, T, noisy, 1.8)
    assert np.all(f.moduli_stderr > 0) and np.all(f.times_stderr > 0)
    assert np.all(np.abs(f.moduli - [1.7, 1.2]) < 4 * f.moduli_stderr)
    assert np.all(np.abs(f.times - [0.6, 6.5]) < 4 * f.times_stderr)
    # less noise, smaller errors
    g = m.fit_relaxation(GUESS, T, clean + 0.1 * (noisy - clean), 1.8)
    np.testing.assert_allclose(g.moduli_stderr, 0.1 * f.moduli_stderr, rtol=0.1)


def test_relaxation_in_seconds_gives_seconds():
    true = m.ViscoelasticMaterial(equilibrium=NH, branches=[(NH, 2.0, seconds(3.0))])
    guess = m.ViscoelasticMaterial(equilibrium=NH, branches=[(NH, 1.0, seconds(1.0))])
    data = m.relaxation_stress(true, seconds(T), 1.5)
    f = m.fit_relaxation(guess, seconds(T), data, 1.5)
    assert f.material.branches[0].time.kind == "time"
    assert f.material.branches[0].time.si == pytest.approx(3.0, rel=1e-6)
    with pytest.raises(ValueError, match="time unit"):
        m.fit_relaxation(GUESS, seconds(T), data, 1.5)


@pytest.mark.slow
def test_creep_recovers_branch():
    true = m.ViscoelasticMaterial(equilibrium=NH, branches=[(NH, 2.0, 20.0)])
    mem = m.CircularMembrane(true, chi=1.0, damping=4.0)
    t = np.linspace(0.0, 200.0, 81)
    lam = m.simulate(mem, np.full(t.size, 0.2), t[-1], times=t).stretch
    guess = m.ViscoelasticMaterial(equilibrium=NH, branches=[(NH, 1.0, 10.0)])
    f = m.fit_creep(m.CircularMembrane(guess, chi=1.0, damping=4.0), t, lam, 0.2)
    np.testing.assert_allclose([f.moduli[0], f.times[0]], [2.0, 20.0], rtol=1e-4)


@pytest.mark.parametrize("args, error, match", [
    ((m.Gent(), T, T, 1.5), TypeError, "ViscoelasticMaterial"),
    ((GUESS, T, T[:-1], 1.5), ValueError, "same length"),
    ((GUESS, T[::-1], T, 1.5), ValueError, "strictly increasing"),
    ((GUESS, T, T * np.nan, 1.5), ValueError, "finite"),
    ((GUESS, T, T, -1.5), ValueError, "stretch must be positive"),
])
def test_bad_relaxation_input(args, error, match):
    with pytest.raises(error, match=match):
        m.fit_relaxation(*args)


@pytest.mark.parametrize("time", [[0.0, -1.0], [0.0, np.nan], [[0.0, 1.0]], [np.inf]])
def test_bad_relaxation_stress_time(time):
    # before: a negative time interpolated at log(-1) = nan, silently
    with pytest.raises(ValueError, match="finite times >= 0"):
        m.relaxation_stress(TRUE, time, 1.8)


def test_relaxation_stress_of_one_time():
    assert m.relaxation_stress(TRUE, 0.0, 1.8).shape == (1,)


def test_bad_creep_input():
    with pytest.raises(TypeError, match="CircularMembrane"):
        m.fit_creep(GUESS, T, T, 0.1)
    mem = m.CircularMembrane(GUESS, chi=1.0)
    with pytest.raises(ValueError, match="start at 0"):
        m.fit_creep(mem, T[1:], T[1:], 0.1)
    with pytest.raises(ValueError, match="from_physical"):
        m.fit_creep(mem, seconds(T), T, 0.1)
