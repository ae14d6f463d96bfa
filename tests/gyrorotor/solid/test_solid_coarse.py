"""The coarse-mesh start of the stationary modes: interpolation (gyrorotor.solid.coarse),
block Krylov from a start block (gyrorotor.solid.eigen), the block path of
SolidModel.stationary_modes and its fallback to ARPACK."""

import numpy as np
import pytest
import scipy.sparse as sp
import scipy.sparse.linalg as spla

pytest.importorskip("skfem")

from gyrorotor.model.geometry import Material  # noqa: E402
from gyrorotor.model.params import table_2_1_geometry  # noqa: E402
from gyrorotor.model.sections import Rectangle, RectangularTube  # noqa: E402
from gyrorotor.solid import model as solid_model  # noqa: E402
from gyrorotor.solid.coarse import coarse_start, interpolation  # noqa: E402
from gyrorotor.solid.eigen import block_eigsh  # noqa: E402
from gyrorotor.solid.mesh import build_mesh  # noqa: E402
from gyrorotor.solid.model import MODE_TOL, SolidModel  # noqa: E402

AL = Material(68.9e9, 26e9, 2710.0)
# the two Table 2.1 systems (bench_solid.py), on coarse meshes here
SYSTEMS = {name: table_2_1_geometry(name) for name in ("asymmetric", "symmetric")}


def _basis(section, size, kind):
    from skfem import Basis, ElementHex2, ElementHexS2

    mesh = build_mesh(section, 0.02, None, size).to_skfem()
    return Basis(mesh, ElementHex2() if kind == "hex27" else ElementHexS2())


@pytest.mark.parametrize("kind", ["hex27", "hex20"])
def test_interpolation_reproduces_a_quadratic_field_on_a_tube_exactly(kind):
    # the hole of the tube: every fine node must find its coarse element (not one across the hole)
    section = RectangularTube(10e-3, 12.5e-3, 6e-3, 8.5e-3)
    coarse, fine = _basis(section, 4e-3, kind), _basis(section, 1.5e-3, kind)

    def field(x):
        return 1.0 + 3 * x[0] ** 2 - 2 * x[1] * x[2] + 5 * x[2] + x[0] * x[1]

    x = np.asarray(fine.doflocs)
    P = interpolation(coarse, x)
    assert P.shape == (x.shape[1], coarse.N)
    assert np.allclose(P @ field(np.asarray(coarse.doflocs)), field(x), rtol=0, atol=1e-12)
    assert np.allclose(P @ np.ones(coarse.N), 1.0)  # partition of unity


def test_interpolation_of_a_smooth_field_converges():
    section = Rectangle(6e-3, 8e-3)
    x = np.asarray(_basis(section, 1e-3, "hex20").doflocs)
    exact = np.sin(200 * x[2]) * np.cos(150 * x[0])
    errs = []
    for size in (4e-3, 2e-3):
        b = _basis(section, size, "hex20")
        d = np.asarray(b.doflocs)
        errs.append(np.max(np.abs(interpolation(b, x) @ (np.sin(200 * d[2]) * np.cos(150 * d[0]))
                                  - exact)))
    assert errs[1] < errs[0] / 4  # quadratic elements: about h^3


@pytest.mark.parametrize("kwargs, match", [({"x": np.zeros((2, 4))}, "shape"),
                                           ({"candidates": 0}, "candidates")])
def test_interpolation_bad_input(kwargs, match):
    b = _basis(Rectangle(4e-3, 4e-3), 4e-3, "hex20")
    args = {"x": np.zeros((3, 4)), **kwargs}
    with pytest.raises(ValueError, match=match):
        interpolation(b, **args)


@pytest.fixture(scope="module")
def pair():
    section, body = SYSTEMS["asymmetric"]
    c = SolidModel.from_geometry(section, 0.08, AL, body, element_size=12e-3, element="hex20")
    f = SolidModel.from_geometry(section, 0.08, AL, body, element_size=4e-3, element="hex20")
    return c, f


def test_coarse_start_approximates_the_fine_modes_and_copies_the_rigid_coordinates(pair):
    c, f = pair
    coarse, fine = c.stationary_modes(4), f.stationary_modes(4)
    u = coarse_start(c, f, coarse.shapes)
    assert np.array_equal(u[-6:], coarse.shapes[-6:])  # (a, theta) of the tip body
    M = f.matrices.M
    u /= np.sqrt(np.einsum("ij,ij->j", u, M @ u))
    # 12 mm (one element across the walls) on 4 mm: measured |cos| >= 0.99995 in the M norm
    assert np.all(np.abs(np.einsum("ij,ij->j", u, M @ fine.shapes)) > 0.9999)


def test_coarse_start_bad_input(pair):
    c, f = pair
    with pytest.raises(ValueError, match="shapes"):
        coarse_start(c, f, np.zeros((c.matrices.ndof + 1, 2)))
    free = SolidModel.from_geometry(Rectangle(4e-3, 4e-3), 0.08, AL, element_size=8e-3)
    with pytest.raises(ValueError, match="rigid coordinates"):
        coarse_start(free, f, np.zeros((free.matrices.ndof, 1)))


def test_block_eigsh_from_a_start_block_finds_a_double_eigenvalue():
    n = 400
    d = np.concatenate([[1.0, 2.0, 2.0], np.linspace(3.0, 50.0, n - 3)])
    K = sp.diags(d).tocsc()
    rng = np.random.default_rng(1)
    start = np.eye(n)[:, :3] + 0.1 * rng.standard_normal((n, 3)) / np.sqrt(n)  # approximate
    vals, vecs, res = block_eigsh(K, sp.identity(n), spla.splu(K).solve, 3, tol=1e-9,
                                  start=start, guard=2)
    assert vals == pytest.approx([1.0, 2.0, 2.0], rel=1e-12) and res < 1e-8
    assert np.allclose(vecs.T @ vecs, np.eye(3), atol=1e-10)


@pytest.mark.parametrize("kwargs, match", [({"start": np.zeros((300, 2))}, "start"),
                                           ({"start": np.zeros((299, 3))}, "start"),
                                           ({"start": np.ones((300, 3)), "guard": -1}, "guard"),
                                           ({"maxiter": 0}, "maxiter")])
def test_block_eigsh_bad_start_input(kwargs, match):
    K = sp.identity(300, format="csc")
    with pytest.raises(ValueError, match=match):
        block_eigsh(K, K, spla.splu(K).solve, 3, **kwargs)


@pytest.mark.parametrize("name", ["asymmetric", "symmetric"])
def test_block_path_gives_the_arpack_modes(monkeypatch, name):
    monkeypatch.setattr(solid_model, "BLOCK_MIN", 0)  # the 1 mm path on a 4 mm mesh
    section, body = SYSTEMS[name]
    m = SolidModel.from_geometry(section, 0.08, AL, body, element_size=4e-3, element="hex20")
    modes = m.stationary_modes(8)
    assert modes.method == "block"
    assert np.all(modes.residuals < MODE_TOL)
    ref = m._arpack_modes(8)
    f = np.sqrt(ref[0][:8]) / (2 * np.pi)
    assert modes.frequencies_hz == pytest.approx(f, rel=1e-9)
    if name == "symmetric":  # both copies of the double bending modes (809 Hz, 14.9 kHz)
        hz = modes.frequencies_hz
        assert hz[1] == pytest.approx(hz[0], rel=1e-6) and hz[7] == pytest.approx(hz[6], rel=1e-6)
        assert sorted(modes.kinds[:2]) == ["bending-1", "bending-2"]
    K, M, x = m.matrices.K, m.matrices.M, modes.shapes
    assert np.allclose(x.T @ (M @ x), np.eye(8), atol=1e-9)
    lam = (2 * np.pi * modes.frequencies_hz) ** 2
    res = np.linalg.norm(K @ x - (M @ x) * lam, axis=0) / np.linalg.norm(K @ x, axis=0)
    assert res == pytest.approx(modes.residuals, rel=1e-3, abs=1e-13)


def test_block_path_falls_back_to_arpack_when_it_does_not_converge(monkeypatch, pair):
    monkeypatch.setattr(solid_model, "BLOCK_MIN", 0)
    monkeypatch.setattr(solid_model, "BLOCK_STEPS", 1)  # one block is not enough
    section, body = SYSTEMS["asymmetric"]
    m = SolidModel.from_geometry(section, 0.08, AL, body, element_size=4e-3, element="hex20")
    modes = m.stationary_modes(8)
    assert modes.method == "arpack"
    assert modes.frequencies_hz == pytest.approx(pair[1].stationary_modes(8).frequencies_hz,
                                                 rel=1e-10)


def test_block_path_falls_back_when_a_mode_is_missing(monkeypatch):
    # a block result whose j-th frequency is far above the coarse model's j-th (a missed copy of
    # a double mode shifts the list) is not trusted
    monkeypatch.setattr(solid_model, "BLOCK_MIN", 0)
    real = solid_model.block_eigsh

    def drop_second(K, M, solve, count, **kwargs):  # count modes, the second one missing
        vals, vecs, res = real(K, M, solve, count + 1, **{**kwargs, "maxiter": 6})
        return np.delete(vals, 1), np.delete(vecs, 1, axis=1), res

    monkeypatch.setattr(solid_model, "block_eigsh", drop_second)
    section, body = SYSTEMS["symmetric"]
    m = SolidModel.from_geometry(section, 0.08, AL, body, element_size=4e-3, element="hex20")
    modes = m.stationary_modes(4)
    assert modes.method == "arpack"
    assert modes.frequencies_hz[1] == pytest.approx(modes.frequencies_hz[0], rel=1e-6)


def test_small_models_and_many_modes_use_arpack(monkeypatch, pair):
    assert pair[1].matrices.ndof < solid_model.BLOCK_MIN
    assert pair[1].stationary_modes(4).method == "arpack"
    monkeypatch.setattr(solid_model, "BLOCK_MIN", 0)
    section, body = SYSTEMS["asymmetric"]
    m = SolidModel.from_geometry(section, 0.08, AL, body, element_size=4e-3, element="hex20")
    assert m.stationary_modes(solid_model.BLOCK_COUNT + 1).method == "arpack"
