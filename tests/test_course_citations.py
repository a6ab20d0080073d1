"""Citations: author–year text in JupyterLab, the sphinxcontrib-bibtex role in the book build."""

import pytest

from shaketable_lab.course import cite
from shaketable_lab.course.citations import BUILD_ENV


def test_textual_and_parenthetical_text():
    assert cite.t("karnopp1985").text() == "Karnopp (1985)"
    assert cite.p("tustin1947", "gelb1968").text() == "(Tustin, 1947; Gelb and Vander Velde, 1968)"
    assert repr(cite.p("karnopp1985")) == "(Karnopp, 1985)"


def test_jupyterlab_gets_plain_text_and_the_build_gets_the_role(monkeypatch):
    monkeypatch.delenv(BUILD_ENV, raising=False)
    assert cite.t("karnopp1985")._repr_mimebundle_() == {"text/plain": "Karnopp (1985)"}
    monkeypatch.setenv(BUILD_ENV, "1")
    bundle = cite.p("tustin1947", "gelb1968")._repr_mimebundle_()
    assert bundle["text/markdown"] == "{cite:p}`tustin1947,gelb1968`"
    assert bundle["text/plain"].startswith("(Tustin")


def test_unknown_or_missing_keys_are_refused():
    with pytest.raises(ValueError, match="no entry 'nobody2020'"):
        cite.t("nobody2020")
    with pytest.raises(ValueError, match="at least one"):
        cite.p()
    with pytest.raises(TypeError, match="string"):
        cite.p(1985)
