"""Periodic orbits and response curves of viscoelastic membranes (issue 17, part B).

Every check compares with an independent computation: long CVODES runs of the
full state (``floquet.stroboscopic``), the python-control linearisation
``m.linearize`` of the viscoelastic membrane, the elastic harmonic balance in
the limits of fast and slow relaxation, three Floquet methods, and the energy
balance of Eq. 5.7 with the dashpots (derived in ``PeriodicOrbit.energy_balance``).
"""

import math
import warnings

import numpy as np
import pytest

import membrane as m
from membrane.periodic.floquet import stroboscopic
from membrane.periodic.harmonic import resample
from membrane.periodic.viscous import viscous_system
from membrane.periodic.viscous_floquet import _jacobians

PHI_DC, PHI_AC, OMEGA = 0.2, 0.02, 2.0


def _membrane(tau=2.0, modulus=1.0, damping=0.05):
    v = m.ViscoelasticMaterial(equilibrium=m.Gent(Jm=138.8),
                               branches=[(m.NeoHookean(), modulus, tau)])
    return m.CircularMembrane(v, chi=1.0, damping=damping)


MEM = _membrane()


def _full_state(orb):
    """[lam, lam', xi...] at tau = 0."""
    return np.concatenate([[orb.stretch[0], orb.rate[0]], orb.inelastic[:, 0]])


def test_the_elastic_code_rejected_viscoelastic_membranes_and_now_solves_them():
    orb = m.periodic_orbit(MEM, PHI_DC, PHI_AC, OMEGA, harmonics=10)
    assert isinstance(orb, m.PeriodicOrbit)
    assert orb.inelastic.shape == (1, orb.stretch.size)
    assert orb.multipliers.shape == (3,)  # the full state [lam, lam', xi]
    assert orb.stable and orb.error < 1e-12 and orb.defect < 1e-9


def test_stable_orbit_equals_a_long_cvodes_run_of_the_full_state():
    orb = m.periodic_orbit(MEM, PHI_DC, 0.05, 4.0, harmonics=16)
    x0 = _full_state(orb)
    strobe = stroboscopic(MEM, orb.waveform, orb.omega, x0, 100)
    assert np.max(np.abs(strobe - x0[:, None])) < 1e-8
    # and a run from the relaxed rest state converges onto it (|rho| < 1)
    rest = MEM.rest_state(m.equilibria(MEM, PHI_DC)[0].stretch)
    late = stroboscopic(MEM, orb.waveform, orb.omega, rest, 200)[:, -1]
    assert np.max(np.abs(late - x0)) < 1e-8


@pytest.mark.filterwarnings("ignore::membrane.PeriodicAccuracyWarning")
def test_refinement_in_harmonics_converges_and_the_tail_bounds_the_error():
    ref = m.periodic_orbit(MEM, PHI_DC, 0.05, 4.0, harmonics=24)
    errors, estimates = [], []
    for h in (2, 4, 6, 8):
        orb = m.periodic_orbit(MEM, PHI_DC, 0.05, 4.0, harmonics=h, floquet="hill")
        fine = resample(orb.stretch, ref.stretch.size)
        errors.append(np.max(np.abs(fine - ref.stretch)))
        estimates.append(orb.error)
    assert all(b < 0.2 * a for a, b in zip(errors, errors[1:], strict=False))  # exponential
    assert all(e <= 3 * est for e, est in zip(errors, estimates, strict=True))


@pytest.mark.parametrize("ratio", [0.5, 0.98, 1.5])
def test_small_amplitude_is_the_linearised_viscoelastic_response(ratio):
    """phi_ac -> 0: the first harmonic is ac G(i Omega) of m.linearize (all states)."""
    eq = m.equilibria(MEM, PHI_DC)[0]
    sys = m.linearize(MEM, eq)
    a, b, c = (np.asarray(x) for x in (sys.A, sys.B, sys.C))
    w0 = m.natural_frequency(MEM, eq)
    om, ac = ratio * w0, 1e-5
    g = (c @ np.linalg.solve(1j * om * np.eye(a.shape[0]) - a, b))[0, 0]
    orb = m.periodic_orbit(MEM, PHI_DC, ac, om, harmonics=4)
    first = 2 * np.fft.fft(orb.stretch)[1] / orb.stretch.size
    assert first == pytest.approx(ac * g, rel=1e-3)
    # the branch adds a loss: the response is not the elastic one of either limit
    k_lt = float(MEM.long_term().stiffness(eq.stretch, PHI_DC))
    elastic = 8 * eq.stretch**3 * PHI_DC / abs(k_lt - om**2 + 1j * MEM.damping * om)
    assert abs(abs(g) - elastic) > 1e-2 * elastic


@pytest.mark.parametrize("tau", [1e-4, 1e-5])
def test_fast_relaxation_is_the_long_term_elastic_orbit(tau):
    mem = _membrane(tau=tau)
    orb = m.periodic_orbit(mem, PHI_DC, PHI_AC, OMEGA, harmonics=8)
    ela = m.periodic_orbit(mem.long_term(), PHI_DC, PHI_AC, OMEGA, harmonics=8)
    assert np.max(np.abs(orb.stretch - ela.stretch)) < 0.5 * tau  # O(tau)
    assert np.max(np.abs(orb.inelastic[0] - orb.stretch)) < 10 * tau  # the dashpot follows


@pytest.mark.parametrize("tau", [1e4, 1e6])
def test_slow_relaxation_is_the_instantaneous_elastic_orbit(tau):
    """tau -> inf: the branch is frozen at the mean inelastic stretch of the orbit."""
    mem = _membrane(tau=tau)
    orb = m.periodic_orbit(mem, PHI_DC, PHI_AC, OMEGA, harmonics=8)
    frozen = float(np.mean(orb.inelastic))
    ela = m.periodic_orbit(mem.instantaneous(frozen), PHI_DC, PHI_AC, OMEGA, harmonics=8)
    assert np.max(np.abs(orb.stretch - ela.stretch)) < 5e-3 / tau  # O(1/tau)
    assert np.ptp(orb.inelastic) < 5e-3 / tau


def test_a_branch_of_zero_modulus_leaves_the_elastic_orbit_unchanged():
    orb = m.periodic_orbit(_membrane(modulus=0.0), PHI_DC, PHI_AC, OMEGA, harmonics=8)
    ela = m.periodic_orbit(MEM.long_term(), PHI_DC, PHI_AC, OMEGA, harmonics=8)
    assert np.max(np.abs(orb.stretch - ela.stretch)) < 1e-13


@pytest.mark.parametrize("damping", [0.05, 0.0])
def test_energy_balance_with_the_dashpots(damping):
    mem = _membrane(damping=damping)
    orb = m.periodic_orbit(mem, PHI_DC, 0.05, 4.0, harmonics=16)
    work, dissipated = orb.energy_balance()
    assert work > 0 and abs(work - dissipated) < 1e-8 * work
    t, lam, rate = orb.dense(8 * orb.stretch.size)
    viscous = float(np.mean(damping * rate**2) * orb.period)
    assert dissipated - viscous > 0.05 * work  # the branch dissipates a real share
    if damping == 0.0:
        assert orb.stable  # without viscous damping the dashpots alone damp the orbit


def test_floquet_methods_agree_on_the_full_state():
    rho = {f: m.periodic_orbit(MEM, PHI_DC, 0.05, 4.0, harmonics=16, floquet=f).multipliers
           for f in ("monodromy", "magnus", "hill")}
    for f in ("magnus", "hill"):
        assert np.allclose(np.sort_complex(rho[f]), np.sort_complex(rho["monodromy"]),
                           atol=1e-7)
    # Liouville: det M = exp(int trace A), trace A = -c/m - (d xi'/d xi) along the orbit
    orb = m.periodic_orbit(MEM, PHI_DC, 0.05, 4.0, harmonics=16)
    vs = viscous_system(MEM, (1.0,), (), 16, 1)
    z = vs.join(orb.stretch, orb.inelastic)
    blocks = _jacobians(vs, vs.state(z, 4.0), vs.phi(np.array([4.0, PHI_DC, 0.05])))
    det = math.exp(np.mean(np.trace(blocks, axis1=1, axis2=2)) * orb.period)
    assert np.prod(rho["monodromy"]).real == pytest.approx(det, rel=1e-7)


def test_vhb4910_in_physical_units_resonates_at_the_instantaneous_frequency():
    from gyromembrane.units import hz, kilovolts

    mem = m.CircularMembrane.from_physical(
        m.VHB4910_VISCOELASTIC, m.VHB4910_G_EQ, m.VHB4910.permittivity, m.VHB4910.density,
        thickness=1e-3, radius=6.35e-3, prestretch=2.0, damping=0.05)
    orb = m.periodic_orbit(mem, kilovolts(2), kilovolts(0.1), hz(500), harmonics=8)
    assert orb.multipliers.size == 5 and orb.stable and orb.defect < 1e-9
    work, dissipated = orb.energy_balance()
    assert abs(work - dissipated) < 1e-8 * work
    # the mean inelastic stretches relax to the mean stretch (tau >> the period)
    assert np.allclose(orb.inelastic.mean(axis=1), orb.mean_stretch, atol=1e-4)


def test_frequency_response_follows_both_folds_of_a_viscoelastic_membrane():
    mem = _membrane(tau=500.0, damping=0.02)
    with warnings.catch_warnings():
        warnings.simplefilter("error", m.PeriodicAccuracyWarning)
        frc = m.frequency_response(mem, PHI_DC, 0.005, omega=(4.0, 5.5), harmonics=8,
                                   points=60)
    assert frc.reason == "p_bounds" and frc.inelastic.shape[1:] == (1, 17)
    assert [f.kind for f in frc.folds] == ["fold", "fold"]
    assert all(f.converged for f in frc.folds)
    lo, hi = sorted(f.value for f in frc.folds)
    inside = (frc.omega > lo) & (frc.omega < hi)
    middle = inside & (frc.amplitude > np.median(frc.amplitude[inside]))
    assert not frc.stable[middle].all() and frc.stable[~inside].all()
    # the folds lie near the instantaneous natural frequency, not the long-term one
    eq = m.equilibria(mem, PHI_DC)[0]
    assert abs(lo / m.natural_frequency(mem, eq) - 1) < 0.05
    orb = frc.orbit(int(np.argmax(frc.amplitude)))
    assert orb.inelastic is not None
    w, d = orb.energy_balance()
    assert abs(w - d) < 1e-5 * w
    with pytest.raises(ValueError, match="viscoelastic"):
        frc.period_doubled(m.BranchPoint("period-doubling", 5.0, 0, frc.samples[0], 0.0, True))


def test_continue_orbit_in_phi_ac_of_a_viscoelastic_orbit():
    orb = m.periodic_orbit(MEM, PHI_DC, 0.01, OMEGA, harmonics=6)
    br = m.continue_orbit(orb, "phi_ac", (0.0, 0.03), points=10)
    assert br.reason == "p_bounds" and br.multipliers.shape[1] == 3
    end = m.periodic_orbit(MEM, PHI_DC, float(br.phi_ac[-1]), OMEGA, harmonics=6)
    assert np.max(np.abs(end.stretch - br.samples[-1])) < 1e-9


def test_a_guess_orbit_restarts_newton_on_all_states():
    orb = m.periodic_orbit(MEM, PHI_DC, PHI_AC, OMEGA, harmonics=6)
    again = m.periodic_orbit(MEM, PHI_DC, PHI_AC, OMEGA, harmonics=10, guess=orb)
    plain = m.periodic_orbit(MEM, PHI_DC, PHI_AC, OMEGA, harmonics=10, guess=orb.stretch)
    assert np.max(np.abs(again.stretch - plain.stretch)) < 1e-12
    assert np.max(np.abs(again.inelastic - plain.inelastic)) < 1e-12


@pytest.mark.parametrize("guess, error", [
    (np.ones(4), ValueError),
    (np.full(5, np.nan), ValueError),
    ("abc", TypeError),
    (object(), TypeError),
])
def test_bad_guess(guess, error):
    with pytest.raises(error, match="guess"):
        m.periodic_orbit(MEM, PHI_DC, PHI_AC, OMEGA, harmonics=4, guess=guess)


def test_a_branch_that_never_relaxes_is_rejected():
    with pytest.raises(ValueError, match="never relaxes.*instantaneous"):
        m.periodic_orbit(_membrane(tau=math.inf), PHI_DC, PHI_AC, OMEGA, harmonics=4)


@pytest.mark.parametrize("call", [
    lambda mem: m.backbone(mem, PHI_DC),
    lambda mem: m.ac_stability_boundary(mem, PHI_DC, omega=(1.0, 2.0)),
])
def test_elastic_only_functions_name_the_viscoelastic_alternatives(call):
    with pytest.raises(ValueError, match="viscoelastic membrane.*long_term"):
        call(MEM)


def test_cli_frequency_response_of_the_viscoelastic_vhb4910():
    import io

    from membrane.cli.app import main

    out = io.StringIO()
    code = main(["frequency-response", "--physical", "vhb4910", "--prestretch", "2",
                 "--viscoelastic", "vhb4910", "--damping", "0.05", "--phi-dc", "0.1",
                 "--phi-ac", "0.01", "--omega", "3:3.2:0.02", "--harmonics", "6", "--csv"],
                out=out)
    lines = out.getvalue().splitlines()
    assert code == 0 and lines[0].startswith("point,omega,amplitude")
    header = lines[0].split(",")
    first = dict(zip(header, lines[1].split(","), strict=True))
    mem = m.CircularMembrane.from_physical(
        m.VHB4910_VISCOELASTIC, m.VHB4910_G_EQ, m.VHB4910.permittivity, m.VHB4910.density,
        thickness=1e-3, radius=6.35e-3, prestretch=2.0, damping=0.05)
    orb = m.periodic_orbit(mem, 0.1, 0.01, 3.0, harmonics=6)
    assert float(first["amplitude"]) == pytest.approx(orb.amplitude, rel=1e-6)


def test_period_doublings_of_a_viscoelastic_branch_have_a_multiplier_minus_one():
    v = m.ViscoelasticMaterial(equilibrium=m.Gent(Jm=138.8),
                               branches=[(m.NeoHookean(), 0.3, 50.0)])
    mem = m.CircularMembrane(v, chi=1.0, damping=0.05)
    w = m.natural_frequency(mem, m.equilibria(mem, PHI_DC)[0])
    frc = m.frequency_response(mem, PHI_DC, 0.1, omega=(1.8 * w, 2.3 * w), harmonics=8,
                               points=60)
    assert len(frc.period_doublings) == 2 and all(p.converged for p in frc.period_doublings)
    for p in frc.period_doublings:
        assert 1.9 * w < p.value < 2.1 * w  # the principal parametric resonance
        orb = m.periodic_orbit(mem, PHI_DC, 0.1, p.value, harmonics=8, guess=p.samples)
        assert np.min(np.abs(orb.multipliers + 1)) < 1e-6


def test_any_waveform_orbit_equals_cvodes_and_balances_energy():
    wf = m.Waveform(PHI_DC, 0.04, cos=(1.0, 0.0, 0.3), sin=(0.0, 0.2))
    orb = m.periodic_orbit(MEM, PHI_DC, 0.04, 1.7, waveform=wf, harmonics=20)
    assert orb.stable and orb.error < 1e-10
    x0 = _full_state(orb)
    strobe = stroboscopic(MEM, orb.waveform, orb.omega, x0, 60)
    assert np.max(np.abs(strobe - x0[:, None])) < 1e-8
    work, dissipated = orb.energy_balance()
    assert abs(work - dissipated) < 1e-8 * abs(work)
