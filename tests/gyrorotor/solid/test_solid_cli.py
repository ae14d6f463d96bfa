"""``gyrorotor solid`` subcommand."""

import json

import pytest

pytest.importorskip("skfem")

from gyrorotor.cli.app import main  # noqa: E402


def test_solid_json_and_plot(tmp_path, capsys):
    png = tmp_path / "campbell.png"
    status = main(["solid", "--preset", "asymmetric", "--element-size", "8e-3", "--speeds",
                   "0:3:0.5", "--count", "2", "--modes", "10", "--plot", str(png), "--json"])
    assert status == 0
    data = json.loads(capsys.readouterr().out)
    assert data["kinds"] == ["bending-1", "bending-2"]
    assert len(data["divergence"]) == 1
    lo, hi = data["divergence"][0]
    assert lo == pytest.approx(data["critical_speeds"][0], abs=1e-5)
    assert hi == pytest.approx(data["critical_speeds"][1], abs=1e-5)
    assert png.stat().st_size > 0
    assert data["tip"] == "rigid" and data["solver"] in ("pardiso", "cholmod", "superlu")


def test_solid_bad_element_size(capsys):
    assert main(["solid", "--element-size", "0"]) == 2
    assert "element_size=0.0" in capsys.readouterr().err


@pytest.mark.parametrize("argv", [["--element", "hex8"], ["--preset", "round"],
                                  ["--tip", "soft"], ["--solver", "mumps"]])
def test_solid_bad_choice(argv, capsys):
    assert main(["solid", *argv]) == 2  # one line on stderr, exit status 2
    assert "invalid choice" in capsys.readouterr().err
