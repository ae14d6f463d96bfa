"""Every Python block of README.md runs as printed, each on its own (a user copies one)."""

import pathlib
import re

import pytest

README = pathlib.Path(__file__).resolve().parents[1] / "README.md"
BLOCKS = re.findall(r"```python\n(.*?)```", README.read_text(), re.S)


def test_readme_has_the_quick_starts():
    assert len(BLOCKS) >= 6
    text = "\n".join(BLOCKS)
    for name in ("g.modes", "g.sweep", "g.to_statespace", "m.CircularMembrane", "m.fit",
                 "m.HybridMembrane"):
        assert name in text


@pytest.mark.slow
@pytest.mark.parametrize("index", range(len(BLOCKS)))
def test_readme_block_runs(index, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    code = compile(BLOCKS[index], f"README.md python block {index}", "exec")
    exec(code, {"__name__": "__readme__"})
