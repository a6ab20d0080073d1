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


def test_mutation_report_fresh_sample_leaves_out_the_first_sample_and_counts_survivors():
    """The estimate for the other mutants: the second sample minus the first, nothing triaged."""
    import mutation_report as mr

    every = {f"shaketable_lab.m.x_f__mutmut_{i}": ("killed" if i % 4 else "survived")
             for i in range(1, 101)}
    every["shaketable_lab.m.x_f__mutmut_7"] = "not checked"
    first = set(mr.sample(every, 30, 1))
    chosen = [n for n in mr.sample(every, 40, 2) if n not in first]
    equivalent = {chosen[0]: "reason"}
    rest = chosen[1:]
    killed = sum(every[n] == "killed" for n in rest)
    unchecked = sum(every[n] == "not checked" for n in rest)
    counted = len(rest) - unchecked
    lo, hi = mr.wilson_interval(killed, counted)
    line = mr.fresh_line(every, first, 40, 2, equivalent)
    assert f"of 40, of which {len(chosen)} lie outside the first" in line
    assert f"{killed} of {counted} killed ({100 * killed / counted:.1f} %" in line
    assert f"95 % interval {100 * lo:.1f}–{100 * hi:.1f} %)" in line
    assert line.endswith(f", {unchecked} not yet checked.") if unchecked else line.endswith(").")
