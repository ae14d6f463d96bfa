"""Issue 17 part A: continuation cache and fixed parameters, adaptive harmonics, the stop
guard on undamped membranes, branch switching at a barely supercritical period doubling."""

import math
import warnings

import casadi as ca
import numpy as np
import pytest

import membrane as m
from membrane.actuator import continuation as cont
from membrane.periodic.doubling import _antiperiodic_part
from membrane.periodic.floquet import monodromy
from membrane.periodic.harmonic import harmonic_system, tail_error

BranchStopWarning = m.BranchStopWarning
GENT = m.Gent(Jm=138.8)
MEM2 = m.CircularMembrane(GENT, chi=1.0, damping=0.02)
MEM5 = m.CircularMembrane(GENT, chi=1.0, damping=0.05)
P_FOLD = 2 / (3 * math.sqrt(3))


def _family():
    x, p, a = ca.SX.sym("x"), ca.SX.sym("p"), ca.SX.sym("a")
    return ca.Function("F", [x, p, a], [x**3 - x - p + a])  # folds at p = a +- P_FOLD


def test_cache_reuses_the_derived_system_and_parameters_shift_the_folds():
    F = _family()
    cont.clear_cache()
    first = cont.continuation(F, [-2.0], -6.0, parameters=[0.0], p_bounds=(-6, 6))
    system = cont._LOCAL.systems[id(F)][1]
    assert system.jacobian_derivative is not None  # built at the first fold
    second = cont.continuation(F, [-2.0], -6.0, parameters=[0.5], p_bounds=(-6, 6))
    assert cont._LOCAL.systems[id(F)][1] is system  # reused, not rebuilt
    assert [f.p for f in first.folds] == pytest.approx([P_FOLD, -P_FOLD], abs=1e-13)
    assert [f.p for f in second.folds] == pytest.approx([0.5 + P_FOLD, 0.5 - P_FOLD], abs=1e-13)
    assert cont.clear_cache() >= 1 and cont.clear_cache() == 0


def test_cache_is_bounded_and_a_nested_run_on_the_same_function_is_independent():
    x, p = ca.SX.sym("x"), ca.SX.sym("p")
    for k in range(cont.CACHE_SIZE + 5):
        cont.continuation(ca.Function("F", [x, p], [x - k * p]), [0.0], 0.0, p_bounds=(0, 0.1))
    assert len(cont._LOCAL.systems) == cont.CACHE_SIZE
    F = _family()
    inner = []

    def stop(xx, pp):  # a callback that runs the same Function with other parameters
        if not inner:
            inner.append(cont.continuation(F, [-2.0], -6.0, parameters=[1.0], p_bounds=(-6, 6)))
        return False

    outer = cont.continuation(F, [-2.0], -6.0, parameters=[0.0], p_bounds=(-6, 6), stop=stop)
    assert outer.folds[0].p == pytest.approx(P_FOLD, abs=1e-13)
    assert inner[0].folds[0].p == pytest.approx(1.0 + P_FOLD, abs=1e-13)


def test_tangent_resumes_at_a_fold():
    # the circle x^2 + p^2 = 1 at its fold p = 1, x = 0: no solution at fixed p = 1.001
    x, p = ca.SX.sym("x"), ca.SX.sym("p")
    F = ca.Function("circle", [x, p], [x**2 + p**2 - 1])
    with pytest.raises(ValueError, match="Newton did not converge"):
        cont.continuation(F, [0.0], 1.001, p_bounds=(-2, 2), max_steps=5)
    res = cont.continuation(F, [0.0], 1.001, tangent=[-1.0, 0.0], step=0.05, p_bounds=(-2, 2),
                            x_bounds=([-2.0], [0.5]))
    assert res.p[0] == pytest.approx(1.0, abs=1e-12)  # corrected on the line x = 0
    assert res.x[1, 0] < 0  # the direction of the given tangent
    assert np.max(np.abs(res.x[:, 0] ** 2 + res.p**2 - 1)) < 1e-10


@pytest.mark.parametrize("kwargs, message", [
    ({"parameters": None}, "pass parameters"),
    ({"parameters": [1.0, 2.0]}, "must have 1 entries"),
    ({"parameters": [math.nan]}, "parameters"),
    ({"tangent": [1.0]}, "tangent must be a nonzero vector of 2"),
    ({"tangent": [0.0, 0.0]}, "tangent must be a nonzero vector"),
])
def test_bad_parameters_and_tangent(kwargs, message):
    kw = {"parameters": [0.0], **kwargs}
    with pytest.raises(ValueError, match=message):
        cont.continuation(_family(), [-2.0], -6.0, **kw)


def test_parameters_given_to_a_two_input_function():
    x, p = ca.SX.sym("x"), ca.SX.sym("p")
    with pytest.raises(ValueError, match="only two inputs"):
        cont.continuation(ca.Function("F", [x, p], [x - p]), [0.0], 0.0, parameters=[1.0])


@pytest.fixture(scope="module")
def fixed_and_adaptive():
    # HB benchmark curve (two folds) with H fixed at 8 and adaptive from 8
    kw = dict(omega=(2.5, 2.9), harmonics=8, points=40)
    return (m.frequency_response(MEM2, 0.2, 0.005, max_harmonics=8, **kw),
            m.frequency_response(MEM2, 0.2, 0.005, **kw))


def test_adaptive_harmonics_meet_the_tolerance_and_record_h(fixed_and_adaptive):
    fixed, adaptive = fixed_and_adaptive
    assert set(fixed.harmonics.tolist()) == {8}
    assert fixed.error.max() > 1e-6  # H = 8 is too few near the folds
    hs = adaptive.harmonics
    assert hs.min() == 8 and hs.max() > 8 and adaptive.reason == "p_bounds"
    # every point meets tol = 1e-6 at its own H (the point where H was raised is replaced)
    assert adaptive.error.max() <= 1e-6
    # H comes back down where fewer harmonics suffice (both ends of the curve)
    assert hs[0] == 8 and hs[-1] == 8
    # samples are stored at the largest H, exactly: the top harmonics of a low-H point are 0
    i = int(np.flatnonzero(hs == 8)[0])
    assert adaptive.samples.shape[1] == 2 * hs.max() + 1
    assert tail_error(adaptive.samples[i]) < 1e-14
    orb = adaptive.orbit(i)
    assert orb.harmonics == 8 and orb.error == pytest.approx(adaptive.error[i])
    # the folds of the adaptive curve agree with an H = 18 solve to 1e-6
    ref = m.frequency_response(MEM2, 0.2, 0.005, omega=(2.5, 2.9), harmonics=18, points=40,
                               max_harmonics=18)
    for f, g in zip(adaptive.folds, ref.folds, strict=True):
        assert f.value == pytest.approx(g.value, abs=1e-6)


@pytest.mark.slow
def test_large_orbit_passes_its_fold_with_adaptive_harmonics():
    # ac_primary_resonance.png: phi_ac = 0.01 stopped at Omega = 2.738 with H = 16, before
    # its fold; with H adapting (16 .. 48) it passes the fold onto the cross-well branch
    kw = dict(omega=(2.2, 3.0), harmonics=16, points=60)
    with pytest.warns(m.PeriodicAccuracyWarning, match="H = 16"):
        fixed = m.frequency_response(MEM2, 0.2, 0.01, max_harmonics=16, **kw)
    assert not fixed.folds and fixed.omega[-1] < 2.74
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", m.PeriodicAccuracyWarning)
        adaptive = m.frequency_response(MEM2, 0.2, 0.01, **kw)
    assert len(adaptive.folds) >= 1 and adaptive.folds[0].value == pytest.approx(2.7379,
                                                                                 abs=1e-3)
    assert adaptive.amplitude.max() > 1.5 * fixed.amplitude.max()
    assert adaptive.harmonics.max() > 16


def test_undamped_membrane_stops_with_the_cause_named():
    mem = m.CircularMembrane(m.Gent(), chi=1.0)  # damping 0, the default
    warnings.simplefilter("ignore", m.PeriodicAccuracyWarning)
    with pytest.warns(BranchStopWarning, match="undamped.*superharmonic resonance of order 2"):
        frc = m.frequency_response(mem, 0.2, 0.01, omega=(0.2, 3.0), harmonics=10, points=100,
                                   max_harmonics=10)
    assert frc.reason != "p_bounds" and frc.omega[-1] < 1.5 and frc.n_points < 200


def test_stall_guard_ends_a_branch_whose_steps_vanish(monkeypatch):
    from membrane.actuator.continuation import ContinuationResult
    from membrane.periodic import adaptive

    def crawling(F, x0, p0, *, stop, **kwargs):  # an engine whose accepted steps vanish
        z = np.asarray(x0, dtype=float)
        xs, ps = [], []
        for k in range(1000):
            xs.append(z)
            ps.append(p0 + 1e-12 * k)
            if stop(z, ps[-1]):
                break
        t = np.tile(np.append(np.zeros(z.size), 1.0), (len(ps), 1))
        return ContinuationResult(x=np.array(xs), p=np.array(ps), tangent=t, stable=None,
                                  folds=(), reason="stop")

    monkeypatch.setattr(adaptive, "continuation", crawling)
    with pytest.warns(BranchStopWarning, match="stall"):
        frc = m.frequency_response(MEM2, 0.2, 0.005, omega=(2.5, 2.9), harmonics=8,
                                   points=40)
    assert frc.reason == "stalled" and frc.n_points == adaptive.STALL_STEPS + 1


def test_undamped_crawl_at_fixed_h_ends_near_the_superharmonic():
    from membrane.periodic.adaptive import trace

    # before: 1100 points crawling at Omega = 0.8935 (k = 3); the engine now ends it early
    mem = m.CircularMembrane(m.Gent(), chi=1.0)
    start = m.periodic_orbit(mem, 0.2, 0.01, 0.85, harmonics=20).samples
    run = trace(mem, m.Waveform(0.2, 0.01), 0.85, "omega", start, 0.85, (0.85, 3.0), 1, 280,
                1, None, None, 1e-3, 20)
    assert run.reason in ("newton", "stalled", "step_min") and len(run.values) < 1100
    assert 0.88 < run.values[-1] < 0.90  # 3 Omega near omega0 = 2.64


@pytest.mark.slow
def test_period_doubling_switch_at_a_small_tongue():
    # phi_ac = 0.05: the multiplier just passes -1 (to -1.0007) between Omega = 5.252 and
    # 5.276; the switched branch leaves nearly vertically (F_x nearly singular on it), which
    # made the old fixed-parameter start fail ("no period-doubled orbit found")
    frc = m.frequency_response(MEM5, 0.2, 0.05, omega=(4.6, 5.8), harmonics=8, points=60)
    assert [round(p.value, 3) for p in frc.period_doublings] == [5.252, 5.276]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", m.PeriodicAccuracyWarning)
        subs = [frc.period_doubled(p, points=20) for p in frc.period_doublings]
    for pd, sub in zip(frc.period_doublings, subs, strict=True):
        assert sub.multiple == 2 and sub.n_points > 10
        assert sub.values[0] == pytest.approx(pd.value, abs=1e-4)
        # every point is period-2T, not T (its odd harmonics over 2T are not zero)
        assert min(_antiperiodic_part(s) for s in sub.samples) > 1e-7
        # and a 2T-periodic solution of the ODE: CVODES shooting defect over 2T
        i = sub.n_points // 3
        orb = sub.orbit(i)
        system = harmonic_system(MEM5, (1.0,), (), orb.harmonics, 2)
        q = np.array([sub.omega[i], 0.2, 0.05])
        _, defect = monodromy(system, (1.0,), (), orb.samples, q)
        assert defect < 1e-6


def _csv_rows(argv):
    import io

    from membrane.cli.app import main

    out = io.StringIO()
    assert main(["frequency-response", "--physical", "vhb4910", "--prestretch", "2",
                 "--damping", "0.05", "--harmonics", "6", "--csv", *argv], out=out) == 0
    lines = [line.split(",") for line in out.getvalue().splitlines()]
    head = lines[0]
    return [dict(zip(head, row, strict=True)) for row in lines[1:] if row[0] == "orbit"]


def test_cli_takes_hz_and_kv_with_physical_scales():
    from membrane.cli.app import build_parser
    from membrane.cli.common import membrane_from_args

    args = build_parser().parse_args(["frequency-response", "--physical", "vhb4910",
                                      "--prestretch", "2", "--phi-dc", "0", "--phi-ac", "0"])
    sc = membrane_from_args(args).scales
    w = 2 * math.pi * sc.time  # Omega per Hz
    si = _csv_rows(["--dc-kv", "2", "--ac-kv", "0.05", "--frequency-hz", "150:170:1"])
    nd = _csv_rows(["--phi-dc", repr(2e3 / sc.voltage), "--phi-ac", repr(50 / sc.voltage),
                    "--omega", f"{150 * w!r}:{170 * w!r}:{w!r}"])
    assert abs(len(si) - len(nd)) <= 1 and len(si) > 20  # STOP - START over STEP rounds
    assert float(si[0]["frequency_hz"]) == pytest.approx(150, rel=1e-12)
    assert float(si[-1]["frequency_hz"]) >= 170
    om_si, om_nd = (np.array([float(r["omega"]) for r in rows]) for rows in (si, nd))
    amp_si, amp_nd = (np.array([float(r["amplitude"]) for r in rows]) for rows in (si, nd))
    assert om_si[0] == pytest.approx(150 * w, rel=1e-10)  # CSV: 12 digits
    inside = om_si <= om_nd[-1]
    np.testing.assert_allclose(amp_si[inside], np.interp(om_si[inside], om_nd, amp_nd),
                               rtol=1e-4)


@pytest.mark.parametrize("argv, message", [
    (["--chi", "1", "--damping", "0.05", "--dc-kv", "1", "--phi-ac", "0.01"],
     "--dc-kv need --physical"),
    (["--chi", "1", "--damping", "0.05", "--phi-dc", "0.2", "--phi-ac", "0.01",
      "--frequency-hz", "1:2:0.1"], "--frequency-hz need --physical"),
])
def test_cli_si_flags_without_scales(argv, message, capsys):
    from membrane.cli.app import main

    assert main(["frequency-response", *argv]) != 0
    assert message in capsys.readouterr().err


def test_too_many_changes_of_h_end_the_branch_with_a_warning(monkeypatch):
    from membrane.periodic import adaptive

    monkeypatch.setattr(adaptive, "_MAX_SEGMENTS", 1)
    with pytest.warns(BranchStopWarning, match="H changed 1 times"):
        frc = m.frequency_response(MEM2, 0.2, 0.005, omega=(2.5, 2.9), harmonics=8,
                                   points=40)
    assert frc.reason == "segments" and frc.omega[-1] < 2.9
    assert frc.harmonics[-1] > 8  # the re-solved point at the raised H is kept


@pytest.mark.parametrize("call, error, message", [
    (lambda: m.frequency_response(MEM2, 0.2, 0.005, omega=(2.5, 2.6), harmonics=8,
                                  max_harmonics=4), ValueError, "max_harmonics must be an int >="),
    (lambda: m.frequency_response(MEM2, 0.2, 0.005, omega=(2.5, 2.6), harmonics=8,
                                  max_harmonics=12.0), TypeError, "max_harmonics must be an int"),
    (lambda: m.continue_orbit(m.periodic_orbit(MEM2, 0.2, 0.005, 2.5, harmonics=6), "omega",
                              (2.5, 2.6), tol=2.0), ValueError, "tol must be in"),
    (lambda: m.continue_orbit(m.periodic_orbit(MEM2, 0.2, 0.005, 2.5, harmonics=6), "omega",
                              (2.5, 2.6), max_harmonics=True), TypeError, "max_harmonics"),
])
def test_bad_adaptive_arguments(call, error, message):
    with pytest.raises(error, match=message):
        call()
