"""The README's measured tables: one writer replaces a marked block and nothing else."""

import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tools"))

from readme_block import write_block  # noqa: E402


def test_write_block_replaces_only_the_named_block(tmp_path):
    readme = tmp_path / "README.md"
    readme.write_text("intro\n<!-- a -->\nold a\n<!-- /a -->\nmiddle\n<!-- b -->\nold b\n<!-- /b -->\nend\n")
    write_block("a", "new a\nsecond line\n", readme)
    assert readme.read_text() == ("intro\n<!-- a -->\nnew a\nsecond line\n<!-- /a -->\nmiddle\n"
                                  "<!-- b -->\nold b\n<!-- /b -->\nend\n")


@pytest.mark.parametrize("body", ["no markers\n", "<!-- a -->\nx\n<!-- /a -->\n<!-- a -->\ny\n<!-- /a -->\n"])
def test_write_block_refuses_a_missing_or_repeated_block_and_writes_nothing(tmp_path, body):
    readme = tmp_path / "README.md"
    readme.write_text(body)
    with pytest.raises(SystemExit, match="needs one <!-- a -->"):
        write_block("a", "new", readme)
    assert readme.read_text() == body


@pytest.mark.parametrize("name", ["benchmark", "lab-latency", "analyze", "mutation", "kernel-mutation"])
def test_the_readme_has_each_block_the_scripts_write(name):
    text = (ROOT / "README.md").read_text()
    assert text.count(f"<!-- {name} -->\n") == 1 and text.count(f"\n<!-- /{name} -->") == 1
