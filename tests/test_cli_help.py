"""The command line's documented interface: every command's ``--help`` against the text on record.

The help is what a user reads to learn the options, their units and their defaults
(argparse's ``%(default)s``, float defaults written short): a change to an option's name, type, choices, default or wording shows up
here.  When a change is meant, write the new texts with::

    python tests/test_cli_help.py --update

and review the difference in ``git diff tests/cli_help/`` like any other change.
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent
RECORD = HERE / "cli_help"
WIDTH = "100"  # argparse wraps the help at the terminal's width: fixed here
RECORDED_WITH = (3, 11)  # argparse's layout changes between Python versions (3.13 reworded usage)


def _parsers():
    from shaketable_lab.cli import PROG, build_parser

    parser = build_parser()
    yield PROG, parser
    (sub,) = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
    yield from sub.choices.items()


def help_texts() -> dict:
    """``{command: its --help text}`` at the recorded width."""
    before = os.environ.get("COLUMNS")
    os.environ["COLUMNS"] = WIDTH
    try:
        return {name: parser.format_help() for name, parser in _parsers()}
    finally:
        if before is None:
            del os.environ["COLUMNS"]
        else:
            os.environ["COLUMNS"] = before


def test_defaults_in_the_help_are_argparse_s_own():
    """A default written out by hand in a help string drifts from the code: argparse fills it in."""
    import ast

    from shaketable_lab.cli import parser

    tree = ast.parse(Path(parser.__file__).read_text(encoding="utf-8"))
    # (under mutation testing the file also holds mutated copies of each function: not read)
    functions = [f for f in ast.walk(tree)
                 if isinstance(f, ast.FunctionDef) and "__mutmut_" not in f.name]
    calls = [node for f in functions for node in ast.walk(f)
             if isinstance(node, ast.Call) and getattr(node.func, "attr", "") == "add_argument"]
    assert len(calls) > 50  # every option is declared there
    for node in calls:
        kw = {k.arg: k.value for k in node.keywords}
        if "help" in kw and isinstance(kw.get("default"), ast.Constant) and kw["default"].value is not None:
            text = ast.unparse(kw["help"])
            assert "default %(default)s" in text or "default" not in text, text


def test_every_command_has_a_recorded_help():
    assert sorted(p.stem for p in RECORD.glob("*.txt")) == sorted(help_texts())


@pytest.mark.skipif(sys.version_info[:2] != RECORDED_WITH,
                    reason=f"the help texts were recorded with Python {RECORDED_WITH[0]}.{RECORDED_WITH[1]}")
@pytest.mark.parametrize("name", sorted(p.stem for p in RECORD.glob("*.txt")))
def test_help_is_the_recorded_text(name):
    texts = help_texts()
    assert name in texts, f"the command {name} has a recorded help but no longer exists"
    expected = (RECORD / f"{name}.txt").read_text(encoding="utf-8")
    assert texts[name] == expected, (
        f"`{name} --help` changed; if the change is meant, run python tests/test_cli_help.py --update")


if __name__ == "__main__":
    if sys.argv[1:] != ["--update"]:
        raise SystemExit("usage: python tests/test_cli_help.py --update")
    RECORD.mkdir(exist_ok=True)
    for old in RECORD.glob("*.txt"):
        old.unlink()
    for name, text in help_texts().items():
        (RECORD / f"{name}.txt").write_text(text, encoding="utf-8")
        print(f"wrote {RECORD.name}/{name}.txt")
