"""Property tests over random admissible parameter sets (hypothesis), not just the presets.

For any beam-tip-body system: M, K, C and K_shear symmetric, G skew, M and K
positive definite; eigenvalues in (lambda, -lambda, conj) quadruples at any speed;
the Galerkin and finite-element discretisations agree on the lowest frequencies;
critical speeds make K - W^2 C singular; a shear-rigid limit bounds the shear-flexible
frequencies from above.  The examples are derandomized (CI stays reproducible); set
PROPERTY_EXAMPLES=N to search more (150 per property passed when this was written).
"""

from __future__ import annotations

import math
import os
import warnings
from dataclasses import replace

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from gyrorotor import ASYMMETRIC, critical_speeds, fem, galerkin

PARAMS = st.builds(
    dict,
    kappa=st.floats(30.0, 3000.0),
    mu=st.floats(1e-4, 1e-2),
    alpha=st.floats(0.3, 4.0),
    k13=st.floats(0.3, 0.9),
    k23=st.floats(0.3, 0.9),
    eta=st.floats(0.0, 2.0),
    nu11=st.floats(0.0, 0.02),
    nu22=st.floats(0.0, 0.02),
    nu33=st.floats(0.0, 0.02),
    d=st.floats(0.0, 0.3),
)


def _system(values):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # PhysicalityWarning for some inertia triples
        return replace(ASYMMETRIC, **values)


def _frequencies(model, speed):
    ev = model.eigenvalues(speed)
    return np.sort(ev.imag[ev.imag > 1e-9])


@settings(max_examples=int(os.environ.get("PROPERTY_EXAMPLES", 15)), deadline=None,
          derandomize=True)
@given(values=PARAMS, speed=st.floats(0.0, 30.0))
def test_structure_and_quadruples(values, speed):
    model = galerkin(_system(values), n=10)
    for mat in (model.M, model.K, model.C, model.K_shear):
        assert np.array_equal(mat, mat.T)
    assert np.array_equal(model.G, -model.G.T)
    assert np.linalg.eigvalsh(model.M).min() > 0 and np.linalg.eigvalsh(model.K).min() > 0
    ev = model.eigenvalues(speed)
    scale = np.abs(ev).max()
    for mirror in (-ev, np.conj(ev)):
        assert np.abs(ev[:, None] - mirror[None, :]).min(axis=1).max() < 1e-8 * scale


@settings(max_examples=int(os.environ.get("PROPERTY_EXAMPLES", 8)), deadline=None,
          derandomize=True)
@given(values=PARAMS, speed=st.floats(0.0, 5.0))
def test_galerkin_and_fem_agree(values, speed):
    p = _system(values)
    gal = _frequencies(galerkin(p, n=16), speed)[:4]
    fe = _frequencies(fem(p, elements=40), speed)[:4]
    np.testing.assert_allclose(fe, gal, rtol=1e-5)


@settings(max_examples=int(os.environ.get("PROPERTY_EXAMPLES", 10)), deadline=None,
          derandomize=True)
@given(values=PARAMS)
def test_critical_speeds_make_the_stiffness_singular(values):
    model = galerkin(_system(values), n=10)
    for w in critical_speeds(model, max_speed=40.0):
        s = np.linalg.svd(model.K - w**2 * model.C, compute_uv=False)
        assert s[-1] < 1e-9 * s[0]


@settings(max_examples=int(os.environ.get("PROPERTY_EXAMPLES", 10)), deadline=None,
          derandomize=True)
@given(values=PARAMS)
def test_shear_rigid_frequencies_bound_the_shear_flexible_ones(values):
    p = _system(values)
    flexible = _frequencies(galerkin(p, n=12), 0.0)[:4]
    rigid = _frequencies(galerkin(_system({**values, "kappa": math.inf}), n=12), 0.0)[:4]
    assert np.all(flexible <= rigid * (1 + 1e-9))
