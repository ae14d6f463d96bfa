"""The ``gyrorotor statespace`` subcommand."""

from __future__ import annotations

import json

import numpy as np
import pytest

from gyrorotor.cli_statespace import main
from gyrorotor.lti import to_statespace
from gyrorotor.params import ASYMMETRIC

ARGS = ["statespace", "--preset", "asymmetric", "--speed", "1.5", "--n", "8",
        "--inputs", "F1", "--outputs", "u1c,u2c", "--damping", "q=1000"]


def test_json_npz_and_bode(tmp_path, capsys):
    png, npz = tmp_path / "bode.png", tmp_path / "model.npz"
    assert main([*ARGS, "--json", "--bode", str(png), "--npz", str(npz)]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["inputs"] == ["F1"] and out["outputs"] == ["u1c", "u2c"]
    expected = to_statespace(ASYMMETRIC, 1.5, n=8, inputs="F1", outputs="u1c,u2c",
                             damping="q=1000")
    poles = np.array([complex(*p) for p in out["poles"]])
    np.testing.assert_allclose(np.sort(np.abs(poles)), np.sort(np.abs(expected.poles())),
                               rtol=1e-10)
    assert out["dc_gain"]["F1->u1c"] == pytest.approx(float(expected[0, 0].dcgain()), rel=1e-9)
    assert set(out["zeros"]) == {"F1->u1c", "F1->u2c"}
    data = np.load(npz)
    np.testing.assert_allclose(data["A"], expected.A)
    assert list(data["outputs"]) == ["u1c", "u2c"] and data["B"].shape == (64, 1)
    assert png.stat().st_size > 10_000


@pytest.mark.parametrize(
    ("extra", "match"),
    [
        (["--inputs", "F9"], "valid input names"),
        (["--damping", "q=-1"], "quality factors must be > 0"),
        (["--modes", "1000"], "modes=1000 is invalid"),
    ],
)
def test_bad_arguments_exit_with_message(capsys, extra, match):
    assert main([*ARGS, *extra]) == 2
    assert match in capsys.readouterr().err
