"""m.simulate under a periodic voltage inside the ODE (issue 17, part D).

The waveform path integrates ``phi = dc + ac * shape(Omega tau)`` as a casadi
expression of tau in one CVODES run; it must equal the sampled path in the limit of
fine sampling, floquet.stroboscopic (the same forcing in the orbit phase), and the
periodic orbits of m.periodic_orbit (the check issue 17 names, to 1e-8).
"""

import math
import pickle

import numpy as np
import pytest

import membrane as m
from gyromembrane.units import UnitError, hz, kilovolts, milliseconds, seconds, volts
from membrane.periodic.floquet import stroboscopic

MEM = m.CircularMembrane(m.Gent(Jm=138.8), chi=1.0, damping=0.05)
OMEGA = 1.5
PERIOD = 2 * math.pi / OMEGA
WAVE = m.Waveform(0.2, 0.01)
VISCO = m.CircularMembrane(
    m.ViscoelasticMaterial(equilibrium=m.Gent(), branches=[(m.NeoHookean(), 1.0, 5.0)]),
    chi=1.0, damping=0.05)
TIGHT = {"rtol": 1e-11, "atol": 1e-13}  # the tolerances of floquet.stroboscopic


def test_sampled_path_converges_to_the_waveform_run():
    # the sampled path interpolates phi linearly: its error falls as h^2, towards the new path
    # (harmonics 1 and 2, cos and sin, to check the whole shape)
    wave = m.Waveform(0.2, 0.01, cos=(1.0, 0.3), sin=(0.0, 0.5))
    t_final = 5 * PERIOD
    errors = []
    for per_period in (100, 200, 400):
        t = np.linspace(0.0, t_final, 5 * per_period + 1)
        new = m.simulate(MEM, wave, t_final, omega=OMEGA, times=t)
        old = m.simulate(MEM, wave.values(OMEGA * t), t_final)
        np.testing.assert_allclose(new.phi, old.phi, rtol=0, atol=1e-15)
        errors.append(np.max(np.abs(new.states - old.states)))
    ratios = np.array(errors[:-1]) / np.array(errors[1:])
    np.testing.assert_allclose(ratios, 4.0, rtol=0.15)  # second order: the sampling error
    assert errors[-1] < 1e-5
    # the whole difference is the h^2 sampling term (ratio 4 to 5 % on the finest pair)
    assert errors[-2] / errors[-1] == pytest.approx(4.0, rel=0.05)


@pytest.mark.parametrize("membrane", [MEM, VISCO], ids=["gent", "viscoelastic"])
def test_equals_stroboscopic_map(membrane):
    periods = 20
    x0 = membrane.rest_state()
    strobe = stroboscopic(membrane, WAVE, OMEGA, x0, periods)
    res = m.simulate(membrane, WAVE, periods * PERIOD, omega=OMEGA, n_points=periods + 1,
                     **TIGHT)
    assert res.states.shape == (membrane.n_states, periods + 1)
    np.testing.assert_allclose(res.states[:, 1:], strobe, rtol=0, atol=1e-9)


def _orbit_grid(orbit, periods):
    """Output times: one per period, then the orbit's nodes over the last period."""
    t = orbit.period
    return np.concatenate([np.arange(periods - 1) * t, (periods - 1) * t + orbit.time,
                           [periods * t]])


@pytest.mark.parametrize("start", ["orbit", "rest"])
def test_long_run_reproduces_periodic_orbit(start):
    # issue 17: "every stable orbit equals a long CVODES run started on it (to 1e-8)"; from
    # rest the transient decays as |rho|^400 = 0.90^400 ~ 1e-18
    orbit = m.periodic_orbit(MEM, 0.2, 0.01, OMEGA)
    assert orbit.stable and np.max(np.abs(orbit.multipliers)) < 0.95
    periods = 400
    x0 = [orbit.stretch[0], orbit.rate[0]] if start == "orbit" else None
    res = m.simulate(MEM, orbit.waveform, periods * orbit.period, omega=orbit.omega, x0=x0,
                     times=_orbit_grid(orbit, periods))
    last = slice(periods - 1, periods - 1 + orbit.time.size)
    np.testing.assert_allclose(res.stretch[last], orbit.stretch, rtol=0, atol=1e-8)
    np.testing.assert_allclose(res.rate[last], orbit.rate, rtol=0, atol=1e-8)
    np.testing.assert_allclose(res.phi[last], orbit.phi, rtol=0, atol=1e-14)


def test_viscoelastic_orbit_reproduced_from_rest():
    orbit = m.periodic_orbit(VISCO, 0.2, 0.01, OMEGA)
    periods = 150  # |rho| <= 0.76: 0.76^150 ~ 1e-18
    res = m.simulate(VISCO, WAVE, periods * PERIOD, omega=OMEGA,
                     times=_orbit_grid(orbit, periods))
    last = slice(periods - 1, periods - 1 + orbit.time.size)
    np.testing.assert_allclose(res.stretch[last], orbit.stretch, rtol=0, atol=1e-8)
    np.testing.assert_allclose(res.inelastic[:, last], np.atleast_2d(orbit.inelastic),
                               rtol=0, atol=1e-8)


def test_dc_plus_ac_keywords_and_result():
    by_keywords = m.simulate(MEM, t_final=10.0, omega=OMEGA, phi_dc=0.2, phi_ac=0.01,
                             n_points=51)
    by_waveform = m.simulate(MEM, WAVE, 10.0, omega=OMEGA, n_points=51)
    np.testing.assert_array_equal(by_keywords.stretch, by_waveform.stretch)
    # the keywords replace a waveform's levels and keep its shape
    sine = m.simulate(MEM, m.Waveform(0.0, 1.0, cos=(), sin=(1.0,)), 10.0, omega=OMEGA,
                      phi_dc=0.2, phi_ac=0.01, n_points=51)
    np.testing.assert_allclose(sine.phi, 0.2 + 0.01 * np.sin(OMEGA * sine.t), atol=1e-15)
    assert sine.waveform.dc == 0.2 and sine.omega == OMEGA
    back = pickle.loads(pickle.dumps(by_waveform))
    assert back.waveform == WAVE and back.omega == OMEGA
    # the energy balance of the run: dE/dtau = P_in - D uses phi(tau); here only E is finite
    assert np.all(np.isfinite(by_waveform.energy))


def test_si_call_equals_the_nondimensional_one():
    v = m.VHB4910
    mem = m.CircularMembrane.from_physical(v.material, v.shear_modulus, v.permittivity,
                                           v.density, thickness=1e-3, radius=6.35e-3,
                                           prestretch=2.0, damping=0.05)
    s = mem.scales
    si = m.simulate(mem, t_final=milliseconds(20), omega=hz(200), phi_dc=kilovolts(4.0),
                    phi_ac=volts(200.0), n_points=101)
    nd = m.simulate(mem, t_final=0.02 / s.time, omega=2 * math.pi * 200 * s.time,
                    phi_dc=4000 / s.voltage, phi_ac=200 / s.voltage, n_points=101)
    np.testing.assert_allclose(si.stretch, nd.stretch, rtol=1e-12)
    np.testing.assert_allclose(si.time_s, np.linspace(0, 0.02, 101), rtol=1e-12)
    np.testing.assert_allclose(si.voltage_v, 4000 + 200 * np.cos(2 * np.pi * 200 * si.time_s),
                               rtol=1e-12)
    # times in seconds are the output grid
    grid = m.simulate(mem, WAVE, t_final=seconds(0.01), omega=hz(200), phi_dc=kilovolts(4.0),
                      phi_ac=volts(200.0), times=seconds(np.linspace(0, 0.01, 51)))
    np.testing.assert_allclose(grid.stretch, si.stretch[:51], rtol=1e-9)


def test_snap_through_under_ac_is_one_clear_error():
    match = r"phi = 0.2 \+ 2 cos\(Omega tau\) at Omega = 1.5 beyond tau = "
    with pytest.raises(m.SimulationError, match=match):
        m.simulate(MEM, m.Waveform(0.2, 2.0), 200.0, omega=OMEGA, n_points=11)


def test_few_outputs_over_a_long_run():
    # CVODES' step limit counts per output interval; one interval of 400 periods must pass
    orbit = m.periodic_orbit(MEM, 0.2, 0.01, OMEGA)
    ends = m.simulate(MEM, WAVE, 400 * PERIOD, omega=OMEGA, n_points=2)
    assert ends.t.size == 2
    assert ends.stretch[-1] == pytest.approx(orbit.stretch[0], abs=1e-8)
    assert ends.rate[-1] == pytest.approx(orbit.rate[0], abs=1e-8)


_SI = m.CircularMembrane.from_physical(m.VHB4910.material, m.VHB4910.shear_modulus,
                                       m.VHB4910.permittivity, m.VHB4910.density,
                                       thickness=1e-3, radius=6.35e-3, prestretch=2.0)


@pytest.mark.parametrize(
    ("membrane", "args", "kwargs", "exc", "match"),
    [
        (MEM, (WAVE, 10.0), {}, TypeError, "needs omega="),
        (MEM, (WAVE, 10.0), {"omega": 0.0}, ValueError, "omega must be a positive"),
        (MEM, (WAVE, 10.0), {"omega": -1.5}, ValueError, "omega must be a positive"),
        (MEM, (WAVE, 10.0), {"omega": math.inf}, ValueError, "omega must be finite"),
        (MEM, (WAVE, 10.0), {"omega": math.nan}, ValueError, "omega must be finite"),
        (MEM, (WAVE, 10.0), {"omega": "1.5"}, TypeError, "omega must be a real number"),
        (MEM, (None, 10.0), {"omega": 1.5, "phi_dc": 0.2}, TypeError, "both phi_dc= and"),
        (MEM, (0.2, 10.0), {"omega": 1.5}, TypeError, "phi must be a membrane.Waveform"),
        (MEM, (lambda t: 0.2, 10.0), {"omega": 1.5}, TypeError, "phi must be a membrane.W"),
        (MEM, (WAVE, 10.0), {"omega": 1.5, "phi_ac": -0.01}, ValueError, "phi_ac must be >= 0"),
        (MEM, (WAVE, 10.0), {"omega": 1.5, "phi_dc": math.nan}, ValueError, "phi_dc must be fi"),
        (MEM, (WAVE, 10.0), {"omega": 1.5, "phi_dc": 1e200}, ValueError, r"\|phi\| must be <="),
        (MEM, (WAVE, -1.0), {"omega": 1.5}, ValueError, "t_final must be finite and positive"),
        (MEM, (WAVE, 10.0), {"omega": 1.5, "times": [0.0, 5.0, 4.0, 10.0]}, ValueError,
         "strictly increasing"),
        (MEM, (WAVE, 10.0), {"omega": 1.5, "n_points": 1}, ValueError, "n_points"),
        (MEM, (), {"voltage": WAVE, "t_final": 10.0, "omega": 1.5}, TypeError,
         "voltage= takes volts"),
        (MEM, (WAVE,), {"omega": 1.5}, TypeError, "t_final is required"),
        (MEM, (WAVE, 10.0), {"omega": hz(50)}, UnitError, "plain"),
        (_SI, (WAVE, seconds(0.01)), {"omega": hz(50)}, UnitError, "nondimensional dc and ac"),
        (_SI, (None, seconds(0.01)), {"omega": hz(50), "phi_dc": kilovolts(4), "phi_ac": 0.01},
         UnitError, "phi_ac plain"),
        (_SI, (None, seconds(0.01)), {"omega": kilovolts(4), "phi_dc": kilovolts(4),
                                      "phi_ac": kilovolts(0.1)}, UnitError, "omega"),
        (MEM, (None, seconds(0.01)), {"omega": hz(50), "phi_dc": kilovolts(4),
                                      "phi_ac": kilovolts(0.1)}, UnitError, "no SI scales"),
    ],
)
def test_bad_periodic_input(membrane, args, kwargs, exc, match):
    with pytest.raises(exc, match=match):
        m.simulate(membrane, *args, **kwargs)


def test_long_constant_run_with_two_outputs_is_not_cut_short():
    # the CVODES step budget grows with the output interval (one interval of 4000 tau here)
    mem = m.CircularMembrane(m.Gent(Jm=138.8), chi=1.0)
    run = m.simulate(mem, 0.2, t_final=4000.0, n_points=2)
    energy = run.energy
    assert np.all(np.isfinite(run.stretch))
    assert abs(energy[-1] - energy[0]) < 1e-6 * abs(energy[0])  # undamped: conserved
