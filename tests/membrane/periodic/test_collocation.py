"""Orthogonal (Gauss) collocation of periodic orbits, cross-checked against harmonic balance,
the CVODES monodromy and long CVODES runs (issue 17: "Collocation and harmonic balance agree;
refinement of the mesh/harmonics converges at the expected order")."""

import math
import warnings

import casadi as ca
import numpy as np
import pytest

import membrane as m
from membrane.periodic.collocation import collocation_system, gauss_scheme, mesh_points

MEM = m.CircularMembrane(m.Gent(Jm=138.8), chi=1.0, damping=0.05)
DC, AC, OMEGA = 0.2, 0.05, 1.5


@pytest.fixture(scope="module")
def hb():
    return m.periodic_orbit(MEM, DC, AC, OMEGA, harmonics=30)  # tail error ~1e-15


@pytest.fixture(scope="module")
def co():
    return m.collocation_orbit(MEM, DC, AC, OMEGA, mesh=40, degree=6)


def test_collocation_equals_harmonic_balance(hb, co):
    # stretch samples at the HB node times (inside the intervals: order degree + 1)
    assert np.max(np.abs(co.states_at(hb.time)[:, 0] - hb.stretch)) < 1e-8
    assert np.max(np.abs(co.states_at(hb.time)[:, 1] - hb.rate)) < 1e-8
    assert abs(co.amplitude - hb.amplitude) < 1e-8
    assert abs(co.mean_stretch - hb.mean_stretch) < 1e-10
    # multipliers condensed from the collocation Jacobian against HB's CVODES monodromy
    assert np.max(np.abs(co.multipliers - hb.multipliers)) < 1e-8
    assert co.stable and hb.stable and co.error < 1e-10


def test_dispatch_from_periodic_orbit(co):
    orb = m.periodic_orbit(MEM, DC, AC, OMEGA, method="collocation", mesh=40, degree=6)
    assert isinstance(orb, m.CollocationOrbit)
    assert np.array_equal(orb.states, co.states)
    assert isinstance(m.periodic_orbit(MEM, DC, AC, OMEGA, harmonics=8), m.PeriodicOrbit)


def test_jacobian_multipliers_match_cvodes_monodromy(co):
    cv = m.collocation_orbit(MEM, DC, AC, OMEGA, mesh=40, degree=6, floquet="monodromy",
                             guess=co)
    assert np.max(np.abs(cv.multipliers - co.multipliers)) < 1e-7
    assert cv.defect < 1e-9  # CVODES started on the orbit returns to it after one period


def test_guess_from_harmonic_balance_orbit(hb, co):
    orb = m.collocation_orbit(MEM, DC, AC, OMEGA, mesh=40, degree=6, guess=hb)
    assert np.max(np.abs(orb.states - co.states)) < 1e-11


@pytest.mark.parametrize("degree", [2, 3])
def test_superconvergence_at_mesh_points(degree):
    """Gauss degree d: error at the mesh points O(h^2d), the estimate tracks it."""
    ref = m.collocation_orbit(MEM, DC, AC, OMEGA, mesh=64, degree=6)
    errors, estimates = [], []
    for mesh in (8, 16, 32):
        orb = m.collocation_orbit(MEM, DC, AC, OMEGA, mesh=mesh, degree=degree, tol=0.5)
        true = ref.states_at(orb.mesh_time)[:, 0] - orb.mesh_states[:, 0]
        errors.append(np.max(np.abs(true)))
        estimates.append(orb.error)
    rates = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert np.all(np.abs(rates - 2 * degree) < 0.6), rates
    ratio = np.array(estimates) / np.array(errors)
    assert np.all((ratio > 0.8) & (ratio < 1.3)), ratio  # the coarse error is |x_h - x_h/2|


def test_accuracy_warning():
    with pytest.warns(m.PeriodicAccuracyWarning, match="mesh-halving error estimate"):
        m.collocation_orbit(MEM, DC, AC, OMEGA, mesh=4, degree=1)


def _square_reference(mem, dc, ac, omega, periods=70):
    """Long CVODES run from rest under the square wave, restarted at every switch."""
    x, p = ca.SX.sym("x", mem.n_states), ca.SX.sym("p", 2)
    integ = ca.integrator("square_run", "cvodes", {"x": x, "p": p, "ode": p[1] * mem.ode(x, p[0])},
                          0.0, 1.0, {"abstol": 1e-14, "reltol": 1e-12})
    segments = [(0.5 * math.pi, 1.0), (math.pi, -1.0), (0.5 * math.pi, 1.0)]  # sign(cos theta)
    state = mem.rest_state(m.equilibria(mem, dc)[0].stretch)
    for _ in range(periods):
        start = state
        for length, level in segments:
            state = np.asarray(integ(x0=state, p=[dc + ac * level, length / omega])["xf"]).ravel()
    return state, float(np.max(np.abs(state - start)))


def test_square_wave_collocation_equals_long_cvodes_run_where_hb_is_algebraic():
    mem = m.CircularMembrane(m.Gent(Jm=138.8), chi=1.0, damping=0.2)
    square = m.PiecewiseWaveform.square(DC, AC)
    x_ref, drift = _square_reference(mem, DC, AC, OMEGA)
    assert drift < 1e-10  # the run has settled on the periodic orbit
    # mesh points on the switches: 20 intervals of degree 4 reach 1e-8 ...
    orb = m.collocation_orbit(mem, DC, AC, OMEGA, waveform=square, mesh=20)
    assert np.max(np.abs(orb.states_at(0.0)[0] - x_ref)) < 1e-8 and orb.error < 1e-9
    assert orb.stable
    # ... a uniform mesh that misses them converges at first order only
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", m.PeriodicAccuracyWarning)
        err = [abs(m.collocation_orbit(mem, DC, AC, OMEGA, waveform=square, mesh=k,
                                       align=False).states_at(0.0)[0, 0] - x_ref[0])
               for k in (21, 41)]
    assert err[1] > 1e-4 and 1.6 < err[0] / err[1] < 2.6
    # harmonic balance on the truncated Fourier series: error ~ 1/H (phi^2 loses the tail)
    hb_err = []
    for h in (10, 20):
        w = square.fourier(h)
        hb = m.periodic_orbit(mem, w.dc, w.ac, OMEGA, waveform=w, harmonics=h, floquet="hill",
                              tol=0.5)
        hb_err.append(abs(hb.stretch[0] - x_ref[0]))
    assert hb_err[1] > 1e-4 and 1.6 < hb_err[0] / hb_err[1] < 2.6


def test_viscoelastic_membrane_collocates_all_states():
    visco = m.ViscoelasticMaterial(equilibrium=m.Gent(), branches=[(m.NeoHookean(), 1.0, 2.0)])
    mem = m.CircularMembrane(visco, chi=1.0, damping=0.05)
    hb = m.periodic_orbit(mem, 0.2, 0.01, 2.0, harmonics=16)
    orb = m.collocation_orbit(mem, 0.2, 0.01, 2.0, mesh=32, degree=5)
    assert orb.states.shape[-1] == 3
    assert np.max(np.abs(orb.states_at(hb.time)[:, 0] - hb.stretch)) < 1e-8
    assert np.max(np.abs(orb.states_at(hb.time)[:, 2] - hb.inelastic[0])) < 1e-8
    assert np.max(np.abs(orb.multipliers - hb.multipliers)) < 1e-7


def test_scheme_and_mesh_properties():
    nodes, c, end, basis = gauss_scheme(3)
    # the derivative weights differentiate polynomials of degree 3 exactly
    assert np.allclose(nodes**3 @ c, 3 * nodes[1:] ** 2)
    assert np.isclose(end @ nodes**3, 1.0)
    pts = mesh_points(10, (0.5 * math.pi, 1.5 * math.pi))
    assert pts.size == 11 and np.any(np.isclose(pts, 0.5 * math.pi))
    assert np.any(np.isclose(pts, 1.5 * math.pi)) and np.all(np.diff(pts) > 0)
    cs = collocation_system(MEM, 6, 2, 2)
    assert np.isclose(cs.times(1.0)[-1], 2 * cs.s.ravel()[-1])


def test_orbit_plot_and_dense(co):
    import matplotlib

    matplotlib.use("Agg")
    ax = co.plot()
    assert ax.get_ylabel() == r"stretch $\lambda$ (-)"
    assert "mesh points" in ax.get_legend().get_texts()[1].get_text()
    t, lam, rate = co.dense(50)
    assert t.shape == lam.shape == rate.shape == (50,)
    assert co.min_stretch <= lam.min() and co.max_stretch >= lam.max()


@pytest.mark.parametrize("kwargs, error, match", [
    ({"mesh": 0}, ValueError, "mesh"),
    ({"mesh": 10_000}, ValueError, "mesh must be an int in 1..5000"),
    ({"degree": 0}, ValueError, "degree"),
    ({"degree": 11}, ValueError, "degree must be an int in 1..10"),
    ({"mesh": 2.5}, TypeError, "mesh"),
    ({"multiple": 3}, ValueError, "multiple"),
    ({"floquet": "hill"}, ValueError, "floquet"),
    ({"align": 1}, TypeError, "align"),
    ({"waveform": "square"}, TypeError, "waveform"),
    ({"guess": np.ones(3)}, ValueError, "guess"),
    ({"waveform": m.PiecewiseWaveform.square(0.2, 0.01), "floquet": "monodromy"}, ValueError,
     "monodromy"),
    ({"waveform": m.PiecewiseWaveform(0.2, 0.01, (0.0, 1.0, 2.0), (1.0, -1.0, 1.0)),
      "mesh": 2}, ValueError, "mesh must be >= 3"),
])
def test_bad_input(kwargs, error, match):
    with pytest.raises(error, match=match):
        m.collocation_orbit(MEM, DC, 0.01, OMEGA, **kwargs)


@pytest.mark.parametrize("kwargs, match", [
    ({"method": "shooting"}, "method must be 'harmonic' or 'collocation'"),
    ({"method": "collocation", "floquet": "hill"}, "floquet"),
])
def test_bad_method(kwargs, match):
    with pytest.raises(ValueError, match=match):
        m.periodic_orbit(MEM, DC, 0.01, OMEGA, **kwargs)


@pytest.mark.parametrize("args, match", [
    ((0.2, 0.01, (1.0,), (1.0,)), "same length >= 2"),
    ((0.2, 0.01, (2.0, 1.0), (1.0, -1.0)), "increase strictly"),
    ((0.2, 0.01, (0.0, 7.0), (1.0, -1.0)), "increase strictly"),
    ((0.2, 0.01, (0.0, 1.0), (1.0, 1.0)), "levels are all equal"),
    ((0.2, -0.01, (0.0, 1.0), (1.0, -1.0)), "ac"),
])
def test_piecewise_waveform_bad_input(args, match):
    with pytest.raises(ValueError, match=match):
        m.PiecewiseWaveform(*args)


def test_piecewise_fourier_series_converges_to_the_waveform():
    w = m.PiecewiseWaveform(0.1, 2.0, (0.5, 2.0, 4.0), (1.0, -0.5, 0.25))
    theta = np.array([1.0, 3.0, 5.0])  # away from the switches
    errs = [np.max(np.abs(w.fourier(h).values(theta) - w.values(theta))) for h in (50, 400)]
    assert errs[1] < errs[0] < 0.05
    with pytest.raises(ValueError, match="duty"):
        m.PiecewiseWaveform.square(0.2, 0.01, duty=1.0)


def test_two_forcing_periods_repeat_the_period_one_orbit(co):
    two = m.collocation_orbit(MEM, DC, AC, OMEGA, mesh=80, degree=6, multiple=2, guess=co)
    t = np.linspace(0.0, co.period, 7)
    assert np.isclose(two.period, 2 * co.period)
    assert np.max(np.abs(two.states_at(t + co.period) - co.states_at(t))) < 1e-10
    assert np.max(np.abs(np.abs(two.multipliers) - np.abs(co.multipliers) ** 2)) < 1e-8


def test_energy_balance_smooth_square_and_viscoelastic(co):
    w, d = co.energy_balance()
    assert d > 0 and abs(w - d) < 1e-8 * d
    mem = m.CircularMembrane(m.Gent(Jm=138.8), chi=1.0, damping=0.2)
    orb = m.collocation_orbit(mem, DC, AC, OMEGA, waveform=m.PiecewiseWaveform.square(DC, AC),
                              mesh=20)
    w, d = orb.energy_balance()
    assert abs(w - d) < 1e-8 * d
    visco = m.ViscoelasticMaterial(equilibrium=m.Gent(), branches=[(m.NeoHookean(), 1.0, 2.0)])
    orb = m.collocation_orbit(m.CircularMembrane(visco, chi=1.0, damping=0.05), 0.2, 0.01, 2.0,
                              mesh=32, degree=5)
    w, d = orb.energy_balance()
    assert abs(w - d) < 1e-8 * d
