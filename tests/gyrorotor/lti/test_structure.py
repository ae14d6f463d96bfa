"""Exact plane structure of the exports: structural Markov parameters 0.0, finite zeros."""

from __future__ import annotations

import control
import matplotlib
import numpy as np
import pytest

from gyrorotor import ASYMMETRIC, SYMMETRIC, discretise, to_statespace
from gyrorotor.lti.plot import root_locus
from gyrorotor.lti.structure import bending_planes, plane_modes
from gyrorotor.lti.system import RotorStateSpace, siso_zeros, transfer_function

matplotlib.use("Agg")
PRESETS = {"symmetric": SYMMETRIC, "asymmetric": ASYMMETRIC}


@pytest.fixture(scope="module")
def models():
    return {k: discretise(p, n=25) for k, p in PRESETS.items()}


@pytest.mark.parametrize("preset", ["symmetric", "asymmetric"])
@pytest.mark.parametrize("modes", [None, 12])
@pytest.mark.parametrize("damping", [None, "q=1000", (0.01, 1e-4)])
def test_coriolis_channel_markov_parameters_are_exactly_zero(models, preset, modes, damping):
    """Issue 12: C A B of F1 -> u2c was -1.2e-14 (modes=12), giving zeros at +/-7.8e8."""
    sys = to_statespace(models[preset], 1.5, inputs="F1", outputs="u2c", damping=damping,
                        modes=modes)
    A, B, C = sys.A, sys.B, sys.C
    assert (C @ B).item() == 0.0 and (C @ A @ B).item() == 0.0
    assert abs((C @ A @ A @ B).item()) > 1.0  # the Coriolis coupling itself, O(W)


@pytest.mark.parametrize("preset", ["symmetric", "asymmetric"])
@pytest.mark.parametrize("modes", [None, 12])
def test_planes_are_exactly_decoupled_at_rest(models, preset, modes):
    sys = to_statespace(models[preset], 0.0, inputs="F1,T2", outputs="u2c,Theta1,u2c_dot",
                        damping="q=1000", modes=modes)
    h = sys(1j * np.array([0.5, 1.8, 7.0]))  # dense solves
    assert np.all(h == 0.0)
    assert np.all(control.frequency_response(sys, np.logspace(-1, 1, 40)).magnitude < 1e-12)
    assert sys["u2c", "F1"].zeros().size == 0  # an identically zero channel has no zeros


def test_plane_modes_live_in_one_plane(models):
    model = models["symmetric"]
    p13, p23 = bending_planes(model)
    assert [model.dofs[i][:2] for i in p13[[0, -1]]] == ["a1", "b2"]
    w2, phi, plane = plane_modes(model)
    assert np.all(np.diff(w2) >= 0)
    other = np.where(plane == 0, 1, 0)
    for k in range(8):
        rows = (p13, p23)[other[k]]
        assert np.all(phi[rows, k] == 0.0)
    np.testing.assert_allclose(phi.T @ model.M @ phi, np.eye(model.ndof), atol=1e-10)
    np.testing.assert_allclose(w2[:2], 1.8475**2, rtol=1e-4)  # Table 4.1, degenerate pair


CASES = [(p, W, m) for p in ("symmetric", "asymmetric") for W in (0.0, 1.5, 10.0)
         for m in (12, None)]


@pytest.mark.parametrize(("preset", "speed", "modes"), [
    pytest.param(*c, marks=pytest.mark.slow) if c[2] is None else c for c in CASES])
def test_no_zero_beyond_a_thousand_times_the_largest_pole(models, preset, speed, modes):
    """Every SISO channel of the default inputs and outputs (issue 12: zeros up to 8.7e16)."""
    sys = to_statespace(models[preset], speed, damping="q=1000", modes=modes)
    largest = np.abs(sys.poles()).max()
    for out in sys.output_labels:
        for inp in sys.input_labels:
            z = sys[out, inp].zeros()
            assert np.all(np.isfinite(z))
            assert z.size == 0 or np.abs(z).max() < 1e3 * largest, (out, inp)


@pytest.mark.parametrize("modes", [None, 12])
@pytest.mark.parametrize("output", ["u1c", "u2c"])
def test_zeros_agree_with_slycot(models, modes, output):
    pytest.importorskip("slycot")
    from scipy.optimize import linear_sum_assignment

    sys = to_statespace(models["asymmetric"], 1.5, damping="q=1000", modes=modes,
                        inputs="F1", outputs=output)
    ours, ref = sys.zeros(), control.StateSpace.zeros(sys)  # ab08nd
    assert ours.size == ref.size == sys.nstates - (2 if output == "u1c" else 3)
    rows, cols = linear_sum_assignment(np.abs(ours[:, None] - ref[None, :]))
    assert np.abs(ours[rows] - ref[cols]).max() < 1e-8 * np.abs(ref).max()


def test_siso_zeros_of_a_known_transfer_function():
    # (s + 1)(s + 2) / ((s + 3)(s^2 + s + 5)(s + 4)) in controllable canonical form
    den = np.poly([-3.0, -4.0, -0.5 + 2.179j, -0.5 - 2.179j]).real
    num = np.poly([-1.0, -2.0])
    n = den.size - 1
    A = np.zeros((n, n))
    A[:-1, 1:] = np.eye(n - 1)
    A[-1] = -den[1:][::-1]
    b = np.zeros(n)
    b[-1] = 1.0
    c = np.zeros(n)
    c[: num.size] = num[::-1]
    np.testing.assert_allclose(np.sort(siso_zeros(A, b, c).real), [-2.0, -1.0], atol=1e-12)
    assert siso_zeros(A, b, np.zeros(n)).size == 0


def test_root_loci_have_axes_set_by_poles_and_zeros(models):
    """python-control's root locus (on the exact transfer function) and ours, F1 -> u2c."""
    import matplotlib.pyplot as plt

    sys = to_statespace(models["asymmetric"], 1.5, inputs="F1", outputs="u2c",
                        damping="q=1000", modes=12)
    assert isinstance(sys, RotorStateSpace)
    tf = transfer_function(sys)
    assert len(tf.den[0][0]) - len(tf.num[0][0]) == 3
    size = max(np.abs(sys.poles()).max(), np.abs(sys.zeros()).max())
    control.root_locus_plot(tf)
    ax = plt.gca()
    assert max(map(abs, (*ax.get_xlim(), *ax.get_ylim()))) < 3 * size
    plt.close("all")
    rl = root_locus(sys, np.r_[0.0, np.logspace(-3, 3, 60)], "F1", "u2c")
    ax = rl.plot()
    assert max(map(abs, (*ax.get_xlim(), *ax.get_ylim()))) < 1.5 * size
    assert np.abs(rl.zeros).max() < 1.01 * np.abs(rl.poles).max()
    plt.close("all")


@pytest.mark.parametrize("bad", [
    "not a system",
    control.tf([1.0], [1.0, 1.0]),
    control.ss([[-1.0]], [[1.0]], [[1.0]], [[0.0]], dt=0.1),  # discrete time
])
def test_transfer_function_rejects_what_is_not_a_continuous_statespace(bad):
    with pytest.raises(TypeError, match="sys must be a continuous-time control.StateSpace"):
        transfer_function(bad)


def test_transfer_function_rejects_feedthrough():
    with pytest.raises(ValueError, match="D = 0"):
        transfer_function(control.ss([[-1.0]], [[1.0]], [[1.0]], [[0.5]]))


@pytest.mark.parametrize(("sys", "omega", "error", "match"), [
    ("not a system", [1.0, 2.0], TypeError, "sys must be"),
    (control.ss([[-1.0]], [[1.0]], [[1.0]], [[0.0]]), [1.0, np.nan], ValueError, "omega"),
    (control.ss([[-1.0]], [[1.0]], [[1.0]], [[0.0]]), [-1.0, 2.0], ValueError, "omega"),
    (control.ss([[-1.0]], [[1.0]], [[1.0]], [[0.0]]), [[1.0, 2.0]], ValueError, "omega"),
])
def test_bode_bad_input_names_the_parameter(sys, omega, error, match):
    from gyrorotor.lti.response import bode

    with pytest.raises(error, match=match):
        bode(sys, omega)
