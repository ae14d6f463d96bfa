"""Branches of periodic orbits: folds of cycles, period doubling, branch switching, backbone,
AC stability boundary, plots and the CLI (issue 17)."""

import io
import math

import matplotlib
import numpy as np
import pytest

import membrane as m
from membrane.cli.app import main
from membrane.periodic.floquet import magnus_monodromy, stroboscopic

matplotlib.use("Agg")

GENT = m.Gent(Jm=138.8)
MEM2 = m.CircularMembrane(GENT, chi=1.0, damping=0.02)
MEM5 = m.CircularMembrane(GENT, chi=1.0, damping=0.05)


@pytest.fixture(scope="module")
def s_curve():
    return m.frequency_response(MEM2, 0.2, 0.005, omega=(2.5, 2.9), harmonics=12, points=80)


@pytest.fixture(scope="module")
def flip():
    return m.frequency_response(MEM5, 0.2, 0.1, omega=(4.6, 5.8), harmonics=8, points=60)


def test_both_folds_and_stability_between_them(s_curve):
    assert len(s_curve.folds) == 2 and all(f.converged for f in s_curve.folds)
    hi, lo = sorted(f.value for f in s_curve.folds)[::-1]
    # the middle (unstable) branch lies between the folds, the outer ones are stable
    i0, i1 = s_curve.folds[0].index, s_curve.folds[1].index
    assert s_curve.stable[: i0 + 1].all() and s_curve.stable[i1 + 1:].all()
    assert not s_curve.stable[i0 + 1: i1 + 1].any()
    assert lo < hi


@pytest.mark.parametrize("which", [0, 1])
def test_a_fold_of_cycles_has_a_multiplier_one(s_curve, which):
    from membrane.periodic.harmonic import harmonic_system

    f = s_curve.folds[which]
    hs = harmonic_system(MEM2, (1.0,), (), (f.samples.size - 1) // 2, 1)  # the fold's own H
    rho = np.linalg.eigvals(magnus_monodromy(hs, m.Waveform(0.2, 0.005), f.samples,
                                             np.array([f.value, 0.2, 0.005])))
    assert np.min(np.abs(rho - 1)) < 1e-4  # the discrete fold, H = 12 (error ~1e-6)


@pytest.mark.slow
def test_period_doubling_is_located_and_switched(flip):
    assert len(flip.period_doublings) == 2
    pd = flip.period_doublings[0]
    assert pd.converged
    from membrane.periodic.harmonic import harmonic_system

    hs = harmonic_system(MEM5, (1.0,), (), 8, 1)
    rho = np.linalg.eigvals(magnus_monodromy(hs, m.Waveform(0.2, 0.1), pd.samples,
                                             np.array([pd.value, 0.2, 0.1])))
    assert np.min(np.abs(rho + 1)) < 1e-6
    sub = flip.period_doubled(points=30)
    assert sub.multiple == 2
    assert sub.values[0] == pytest.approx(pd.value, abs=1e-3)
    # a stable period-2T orbit of the new branch is a 2T-periodic CVODES solution, not T
    i = int(np.flatnonzero(sub.stable & (sub.amplitude < 0.5))[-1])
    orb2 = sub.orbit(i)
    x0 = np.array([orb2.stretch[0], orb2.rate[0]])
    strobe = stroboscopic(MEM5, orb2.waveform, orb2.omega, x0, 40)
    assert np.max(np.abs(strobe[:, 1::2] - x0[:, None])) < 1e-6
    assert np.min(np.abs(strobe[0, 0::2] - x0[0])) > 1e-4


def test_continuation_in_phi_ac_and_phi_dc():
    orb = m.periodic_orbit(MEM5, 0.2, 0.01, 1.5, harmonics=8)
    ac = m.continue_orbit(orb, "phi_ac", (0.0, 0.05), points=20)
    assert ac.reason == "p_bounds" and np.all(np.diff(ac.amplitude[ac.phi_ac > 0.011]) > 0)
    dc = m.continue_orbit(orb, "phi_dc", (0.1, 0.25), points=20, direction=-1)
    assert dc.reason == "p_bounds" and dc.phi_dc[-1] <= 0.1
    assert np.allclose(dc.omega, 1.5) and np.allclose(dc.phi_ac, 0.01)


def test_backbone_small_amplitude_limit_and_cvodes_period():
    mem = m.CircularMembrane(GENT, chi=1.0, eta=0.2)
    w0 = m.natural_frequency(mem, m.equilibria(mem, 0.2)[0])
    bb = m.backbone(mem, 0.2, amplitudes=[1e-4, 0.3])
    assert bb.frequency[0] == pytest.approx(w0, rel=1e-8)
    # CVODES free vibration from the upper turning point: back there after one period
    period = 2 * math.pi / bb.frequency[1]
    res = m.simulate(mem, 0.2, period, x0=[bb.max_stretch[1], 0.0], n_points=20001)
    assert res.stretch[-1] == pytest.approx(bb.max_stretch[1], abs=1e-7)
    assert res.stretch.min() == pytest.approx(bb.min_stretch[1], abs=1e-7)


def test_backbone_softens_towards_the_barrier():
    mem = m.CircularMembrane(GENT, chi=1.0)
    bb = m.backbone(mem, 0.3, amplitudes=np.linspace(0.05, 0.6, 6))
    assert np.all(np.diff(bb.frequency) < 0)


@pytest.mark.slow
def test_ac_stability_boundary_dip_and_cvodes_checks():
    b = m.ac_stability_boundary(MEM5, 0.2, omega=[1.0, 2.6, 5.2], phi_ac_max=0.2,
                                verify=[1, 2], periods=400)
    assert list(b.kind) == ["fold", "fold", "period-doubling"]
    assert b.phi_ac[1] < 0.5 * b.phi_ac[0]  # dip at the primary resonance
    assert b.phi_ac[2] < b.phi_ac[0]  # and at the parametric resonance (2 omega0)
    assert [c.left for c in b.checks] == [False, True, False, True]


def test_plots_label_axes_and_legends(s_curve, flip):
    from membrane.periodic.plot import branch_plot, multipliers_plot

    ax = branch_plot([s_curve, flip], labels=["S", "flip"])
    assert "Omega" in ax.get_xlabel() and ax.get_legend() is not None
    lines = [ln for ln in ax.get_lines() if ln.get_linestyle() == "--"]
    assert lines  # unstable parts dashed
    assert s_curve.plot(quantity="extremes").get_ylabel().startswith("stretch")
    orb = s_curve.orbit(0)
    assert "rate" in orb.plot(kind="phase").get_ylabel()
    assert multipliers_plot([s_curve]).get_xlabel().startswith("Re")
    with pytest.raises(ValueError, match="scales"):
        s_curve.plot(units="si")


def test_cli_frequency_response_csv(tmp_path):
    out = io.StringIO()
    png = tmp_path / "frc.png"
    code = main(["frequency-response", "--chi", "1", "--damping", "0.02", "--phi-dc", "0.2",
                 "--phi-ac", "0.005", "--omega", "2.5:2.9:0.01", "--harmonics", "8", "--csv",
                 "--plot", str(png)], out=out)
    assert code == 0 and png.exists()
    text = out.getvalue().splitlines()
    assert text[0].startswith("point,omega,amplitude")
    assert sum(line.startswith("fold,") for line in text) == 2


@pytest.mark.parametrize("args, message", [
    (["--omega", "3:1:0.1"], "START < STOP"),
    (["--omega", "1:2"], "START:STOP:STEP"),
    (["--harmonics", "0"], "harmonics"),
])
def test_cli_bad_arguments(args, message, capsys):
    code = main(["frequency-response", "--phi-dc", "0.2", "--phi-ac", "0.01", *args],
                out=io.StringIO())
    assert code == 2 and message in capsys.readouterr().err


def test_cli_frequency_response_needs_damping(capsys):
    from membrane.cli.app import main

    assert main(["frequency-response", "--chi", "1", "--phi-dc", "0.2", "--phi-ac", "0.01"],
                out=io.StringIO()) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--damping > 0" in err
