"""The HTML book's accessibility, weight and phone fixes (a Sphinx extension and a command).

``_config.yml`` loads this file as a local Sphinx extension, so ``jupyter-book build .`` (and
``make book``) applies it: at ``config-inited`` it points Sphinx at the MathJax that
``sphinx-mathjax-offline`` copies into the book (no Node.js, no network), loading only the
components the book uses; at ``build-finished`` it rewrites the written pages:

- the theme's Font Awesome *JavaScript* (1.5 MB, it turns every icon into an SVG) is dropped:
  the theme's stylesheet already draws the same icons from its web font;
- Sphinx's search scripts and the 170 kB search index load on the search page only (the
  theme's search-as-you-type is off, so no other page uses them);
- MathJax loads only on pages that have an equation;
- figures embedded as ``data:`` URIs (the figures' HTML display, which carries their alt text)
  are written out to ``_images/`` once, named by content hash, so a page does not carry them
  inline; every notebook figure then loads lazily, carries its pixel size, and is a link to its
  full-size PNG (a tap on a phone opens it);
- the ipywidgets state myst-nb embeds is dropped: the book loads no widget manager (the lab's
  static fallback is what the page shows), so the state is dead weight (440 kB on chapter 11);
- sphinx-design's stylesheet and script load only on pages that use one of its components;
- the theme's stylesheet loses the rules no page can match, and its icon web fonts are cut down
  to the icons the book shows (:func:`slim_icons`; Font Awesome Free, SIL OFL 1.1, subset with
  fontTools, which matplotlib already depends on);
- sphinxcontrib-bibtex's bibliography uses ``role="listitem"`` inside its ``role="list"``
  (``doc-biblioentry`` is deprecated in ARIA 1.2, and the list had no items);
- the navigation's fold-out buttons (``<summary>`` of a page with sub-pages, an icon only) get
  a name, "Show the pages under ...", for screen readers (axe ``summary-name``);
- the root ``index.html`` redirect gets a language, a title and a visible link.

Every rewrite is idempotent (a page rewritten twice is unchanged the second time), so an
incremental build, which rewrites only the pages that changed, leaves the book consistent.

Run by hand on a built book::

    python tools/book_html.py _build/html
"""

from __future__ import annotations

import base64
import hashlib
import html
import os
import re
import struct
import sys
from pathlib import Path

__all__ = ["MATHJAX_COMPONENTS", "fix_book", "fix_page", "purge_css", "root_redirect", "setup", "slim_icons"]

# MathJax 3 components served from _static/mathjax (sphinx-mathjax-offline's copy of 3.2.2):
# TeX input (with ams, newcommand, autoload of further packages), HTML-CSS output, and the
# hidden MathML copy screen readers read. Leaving out the context menu (ui/menu, 426 kB) is
# what makes this lighter than tex-chtml.js.
MATHJAX_COMPONENTS = ["input/tex", "output/chtml", "a11y/assistive-mml"]
MATHJAX_PATH = "mathjax/startup.js"

_FONTAWESOME_JS = re.compile(
    r'[ \t]*(?:<!-- So that users can add custom icons -->\s*)?'
    r'<script defer src="[^"]*_static/scripts/fontawesome\.js[^"]*"></script>\n?')
_SEARCH_JS = re.compile(
    r'[ \t]*<script src="[^"]*(?:_static/searchtools\.js|_static/language_data\.js|searchindex\.js)">'
    r'</script>\n?')
_MATHJAX_CONFIG = re.compile(r'[ \t]*<script>window\.MathJax = .*?</script>\n?', re.S)
_MATHJAX_JS = re.compile(r'[ \t]*<script [^>]*src="[^"]*_static/mathjax/[^"]*"></script>\n?')
_HAS_MATH = re.compile(r'class="[^"]*\bmath\b')
_NOTEBOOK_IMG = re.compile(r'<img (?P<attrs>[^>]*\bsrc="(?P<src>(?:\.\./)*_images/[^"]+)"[^>]*?)\s*/?>')
_BIBENTRY = 'role="doc-biblioentry"'
_NAV_SUMMARY = re.compile(r'(<a class="[^"]*\breference internal\b[^"]*" href="[^"]*">(?P<title>[^<]*)</a>'
                          r'<details[^>]*>)'
                          r'<summary>(?!<span class="visually-hidden">)')
_WIDGET_STATE = re.compile(r'[ \t]*<script type="application/vnd\.jupyter\.widget-state\+json">.*?</script>\n?', re.S)
_WIDGET_MANAGER = re.compile(r'<script[^>]*src="[^"]*(?:html-manager|embed-amd|jupyter-widgets)[^"]*"')
_DESIGN_ASSETS = re.compile(r'[ \t]*(?:<link [^>]*href="[^"]*_static/sphinx-design\.min\.css[^"]*" />'
                            r'|<script [^>]*src="[^"]*_static/design-tabs\.js[^"]*"></script>)\n?')
_USES_DESIGN = re.compile(r'class="(?:[^"]* )?sd-')
_DATA_IMG = re.compile(r'(<img\b[^>]*?\bsrc=")data:image/(png|jpeg|gif|webp);base64,([A-Za-z0-9+/=\s]+)(")')
_EXT = {"png": "png", "jpeg": "jpg", "gif": "gif", "webp": "webp"}


def _png_size(path: Path) -> tuple[int, int] | None:
    """Width and height in pixels from a PNG's header, or None for anything else."""
    try:
        with path.open("rb") as f:
            head = f.read(24)
    except OSError:
        return None
    if len(head) < 24 or head[:8] != b"\x89PNG\r\n\x1a\n" or head[12:16] != b"IHDR":
        return None
    return struct.unpack(">II", head[16:24])


def _link_figures(text: str, page: Path) -> str:
    """Lazy-load notebook figures, give them their size, and wrap each in a link to itself."""
    out, last = [], 0
    for m in _NOTEBOOK_IMG.finditer(text):
        before = text[max(0, m.start() - 200):m.start()]
        if before.rstrip().endswith(">") and re.search(r'<a [^>]*class="[^"]*stl-figure-link[^"]*"[^>]*>\s*$',
                                                        before):
            continue  # already wrapped (a second run)
        if re.search(r"<a\b[^>]*>\s*$", before):
            continue  # already inside a link (Sphinx's own image references)
        attrs = m.group("attrs")
        if "loading=" not in attrs:
            attrs += ' loading="lazy" decoding="async"'
        size = _png_size((page.parent / m.group("src")).resolve())
        if size and "width=" not in attrs:
            attrs += f' width="{size[0]}" height="{size[1]}"'
        src = html.escape(m.group("src"), quote=True)
        out.append(text[last:m.start()])
        out.append(f'<a class="stl-figure-link" href="{src}" '
                   f'title="Open the figure at full size"><img {attrs} /></a>')
        last = m.end()
    out.append(text[last:])
    return "".join(out)


def _write_out_data_images(text: str, page: Path, images: Path) -> str:
    """Replace ``data:`` image sources by files in ``images`` (named by the content's hash)."""
    def repl(m):
        data = base64.b64decode("".join(m.group(3).split()))
        name = hashlib.sha256(data).hexdigest() + "." + _EXT[m.group(2)]
        target = images / name
        if not target.exists():
            images.mkdir(parents=True, exist_ok=True)
            target.write_bytes(data)
        rel = Path(*[".."] * (len(page.parent.relative_to(images.parent).parts))) / "_images" / name
        return m.group(1) + rel.as_posix() + m.group(4)

    return _DATA_IMG.sub(repl, text)


def fix_page(text: str, page: Path, *, search_page: bool = False, images: Path | None = None) -> str:
    """Return ``text`` (one built page, at ``page``) with the book's fixes applied.

    ``images`` is the book's ``_images`` folder, where figures embedded as ``data:`` URIs are
    written out (left inline when it is None).
    """
    text = _FONTAWESOME_JS.sub("", text)
    if not _WIDGET_MANAGER.search(text):
        text = _WIDGET_STATE.sub("", text)
    if not _USES_DESIGN.search(text):
        text = _DESIGN_ASSETS.sub("", text)
    if images is not None:
        text = _write_out_data_images(text, page, images)
    if not search_page:
        text = _SEARCH_JS.sub("", text)
    if not _HAS_MATH.search(text):
        text = _MATHJAX_CONFIG.sub("", text)
        text = _MATHJAX_JS.sub("", text)
    text = text.replace(_BIBENTRY, 'role="listitem"')
    text = _NAV_SUMMARY.sub(lambda m: f'{m.group(1)}<summary><span class="visually-hidden">Show the pages '
                                      f'under {m.group("title")}</span>', text)
    return _link_figures(text, page)


def root_redirect(target: str, title: str) -> str:
    """The root ``index.html``: a redirect that is itself a valid, labelled page."""
    t, h = html.escape(title), html.escape(target, quote=True)
    return ("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\" />\n"
            f"<title>{t}</title>\n<meta http-equiv=\"Refresh\" content=\"0; url={h}\" />\n"
            "</head>\n<body>\n"
            f"<p><a href=\"{h}\">Open the book: {t}</a></p>\n</body>\n</html>\n")


def fix_book(outdir: Path, *, title: str | None = None) -> int:
    """Apply :func:`fix_page` to every page under ``outdir``; return how many pages changed.

    ``title`` names the root redirect page (the book's title); None keeps the title it has, or
    takes the target page's.
    """
    outdir = Path(outdir)
    changed = 0
    root = outdir / "index.html"
    if root.exists():
        old = root.read_text(encoding="utf-8")
        m = re.search(r'http-equiv="Refresh" content="0; url=([^"]+)"', old)
        if m:
            target = html.unescape(m.group(1))
            if title is None:
                named = re.search(r"<title>([^<]+)</title>", old)
                if named is None and (outdir / target).is_file():
                    named = re.search(r"<title>([^<]+)</title>", (outdir / target).read_text(encoding="utf-8"))
                title = html.unescape(named.group(1)).strip() if named else "The book"
            new = root_redirect(target, title)
            if new != root.read_text(encoding="utf-8"):
                root.write_text(new, encoding="utf-8")
                changed += 1
    for page in sorted(outdir.rglob("*.html")):
        rel = page.relative_to(outdir)
        if rel.parts[0] in ("_static", "_sources", "_images", "_lab") or page == root:
            continue
        old = page.read_text(encoding="utf-8")
        new = fix_page(old, page, search_page=rel.as_posix() == "search.html", images=outdir / "_images")
        if new != old:
            page.write_text(new, encoding="utf-8")
            changed += 1
    slim_icons(outdir)
    return changed


# --- the theme's stylesheet and icons --------------------------------------------------------

_THEME_CSS = Path("_static/styles/pydata-sphinx-theme.css")
_FA_FONTS = Path("_static/vendor/fontawesome/webfonts")
_CLASS_ATTR = re.compile(r'class="([^"]*)"')
_WORD = re.compile(r"[A-Za-z_][\w-]*")
_SELECTOR_CLASS = re.compile(r"\.(-?[A-Za-z_][\w-]*)")
# what does not narrow a selector down: attribute tests, strings, :not(...)/:is(...) arguments
_NOT_NARROWING = re.compile(r'\[[^\]]*\]|"[^"]*"|:[\w-]+\((?:[^()]|\([^()]*\))*\)')
_SELECTOR_COMMA = re.compile(r",(?![^()]*\))")
_PUA = re.compile(r"[\ue000-\uf8ff]|\\([0-9a-fA-F]{4,5})")
_SLIM_MARK = "/* cut down by tools/book_html.py: rules for classes the book never uses, icon fonts */"


def _css_items(css: str) -> list[tuple[str, str | None]]:
    """Split a stylesheet into its top-level items: (prelude, block body) or (statement, None)."""
    items, i, start, n = [], 0, 0, len(css)

    def skip_string(j):
        quote = css[j]
        j += 1
        while css[j] != quote:
            j += 2 if css[j] == "\\" else 1
        return j + 1

    while i < n:
        c = css[i]
        if css.startswith("/*", i):
            i = css.index("*/", i + 2) + 2
        elif c in "\"'":
            i = skip_string(i)
        elif c == ";":
            items.append((css[start:i + 1], None))
            i = start = i + 1
        elif c == "{":
            depth, j = 1, i + 1
            while depth:
                ch = css[j]
                if ch in "\"'":
                    j = skip_string(j)
                    continue
                if css.startswith("/*", j):
                    j = css.index("*/", j + 2) + 2
                    continue
                depth += {"{": 1, "}": -1}.get(ch, 0)
                j += 1
            items.append((css[start:i], css[i + 1:j - 1]))
            i = start = j
        else:
            i += 1
    if css[start:].strip():
        items.append((css[start:], None))
    return items


def purge_css(css: str, known: set[str]) -> str:
    """Drop the style rules none of whose selectors can match: each names a class not in ``known``.

    Conservative: classes inside ``:not(...)``, ``:is(...)`` and the like are not counted,
    at-rules other than ``@media``/``@supports``/``@layer`` (fonts, keyframes) are kept whole,
    and Bootstrap's ``bs-*`` classes (built by its script at run time) always count as used.
    """
    out = []
    for prelude, body in _css_items(css):
        head = prelude.strip()
        if body is None or (head.startswith("@") and not head.startswith(("@media", "@supports", "@layer"))):
            out.append(prelude if body is None else f"{prelude}{{{body}}}")
        elif head.startswith("@"):
            inner = purge_css(body, known)
            if inner.strip():
                out.append(f"{prelude}{{{inner}}}")
        elif any(all(c in known or c.startswith("bs-")
                     for c in _SELECTOR_CLASS.findall(_NOT_NARROWING.sub("", sel)))
                 for sel in _SELECTOR_COMMA.split(head)):
            out.append(f"{prelude}{{{body}}}")
    return "".join(out)


def _known_classes(outdir: Path) -> set[str]:
    """Every class a page carries, and every word in a script (which may add it at run time)."""
    known: set[str] = set()
    for page in outdir.rglob("*.html"):
        for attr in _CLASS_ATTR.findall(page.read_text(encoding="utf-8", errors="replace")):
            known.update(attr.split())
    for script in (outdir / "_static").rglob("*.js"):
        known.update(_WORD.findall(script.read_text(encoding="utf-8", errors="replace")))
    return known


def slim_icons(outdir: Path) -> None:
    """Cut the theme's stylesheet and its icon fonts down to what the book uses.

    The stylesheet (311 kB: Bootstrap, the theme, Font Awesome's 1900 icon classes) loses the
    rules :func:`purge_css` finds unreachable; the solid and regular icon fonts are replaced by
    WOFF subsets holding only the glyphs the remaining rules draw (class icons in use and the
    theme's own ``--pst-icon-*``). Runs once per build (a marker comment guards it); does
    nothing if fontTools is missing or the theme's files are not where pydata-sphinx-theme 0.17
    puts them.
    """
    css_path, fonts = outdir / _THEME_CSS, outdir / _FA_FONTS
    if not css_path.exists():
        return
    css = css_path.read_text(encoding="utf-8")
    if _SLIM_MARK in css[:500]:
        return
    css = purge_css(css, _known_classes(outdir))
    try:
        from fontTools import subset
    except ImportError:
        subset = None
    if subset is not None and fonts.is_dir():
        codepoints = set()
        for text in [css] + [f.read_text(encoding="utf-8") for f in (outdir / "_static").glob("*.css")]:
            for m in _PUA.finditer(text):
                cp = int(m.group(1), 16) if m.group(1) else ord(m.group(0))
                if 0xE000 <= cp <= 0xF8FF:
                    codepoints.add(cp)
        for face in ("fa-solid-900", "fa-regular-400"):
            ttf = fonts / f"{face}.ttf"
            if not ttf.exists():
                continue
            options = subset.Options()
            options.flavor = "woff"  # zlib; WOFF2 would need brotli, which the environment lacks
            font = subset.load_font(str(ttf), options)
            subsetter = subset.Subsetter(options)
            subsetter.populate(unicodes=sorted(codepoints))
            subsetter.subset(font)
            subset.save_font(font, str(fonts / f"{face}.subset.woff"), options)
            css = re.sub(rf'src:url\(\.\./vendor/fontawesome/webfonts/{face}\.woff2\) format\("woff2"\),'
                         rf'url\(\.\./vendor/fontawesome/webfonts/{face}\.ttf\) format\("truetype"\)',
                         f'src:url(../vendor/fontawesome/webfonts/{face}.subset.woff) format("woff")', css)
    # the mark goes after @charset, which must stay the first thing in a stylesheet
    charset = re.match(r'@charset "[^"]*";\s*', css)
    head = charset.group(0) if charset else ""
    css_path.write_text(head + _SLIM_MARK + "\n" + css[len(head):], encoding="utf-8")


# --- Sphinx extension -------------------------------------------------------------------

def _configure_mathjax(app, config):
    # sphinx-mathjax-offline sets mathjax_path to its tex-chtml.js (menu included) in its own
    # setup(); config-inited runs after every extension's setup, so this choice stands.
    config.mathjax_path = MATHJAX_PATH
    mj = dict(config.mathjax3_config or {})
    loader = dict(mj.get("loader", {}))
    loader["load"] = list(MATHJAX_COMPONENTS)
    mj["loader"] = loader
    config.mathjax3_config = mj


def _fix_built_book(app, exc):
    if exc is None and app.builder.format == "html":
        fix_book(Path(app.outdir), title=app.config.html_title or app.config.project)


_TAG = re.compile(r"\\tag\{([^}]*)\}")


def _latex_tagged_math(app, doctree, docname):
    """In the PDF, a display equation carrying the paper's number (``\\tag{9}``) is written as
    one ``equation*`` with the tag outside any inner alignment: Sphinx wraps display math in
    ``split``, where amsmath refuses ``\\tag``."""
    if app.builder.format != "latex":
        return
    from docutils import nodes

    for node in doctree.findall(nodes.math_block):
        latex = node.astext()
        tags = _TAG.findall(latex)
        if not tags or node.get("nowrap"):
            continue
        body = _TAG.sub("", latex).strip()
        inner = f"\\begin{{aligned}}{body}\\end{{aligned}}" if "\\\\" in body or "&" in body else body
        new = f"\\begin{{equation*}}{inner}\\tag{{{tags[0]}}}\\end{{equation*}}"
        node["nowrap"] = True
        node.children = [nodes.Text(new)]


def setup(app):
    # The chapters' kernels inherit this: shaketable_lab.course.cite then answers with the
    # sphinxcontrib-bibtex role (a linked citation) instead of JupyterLab's plain author-year text.
    os.environ["SHAKETABLE_LAB_BOOK_BUILD"] = "1"
    app.setup_extension("sphinx-mathjax-offline")
    app.connect("config-inited", _configure_mathjax)
    app.connect("build-finished", _fix_built_book, priority=900)
    app.connect("doctree-resolved", _latex_tagged_math)
    return {"parallel_read_safe": True, "parallel_write_safe": True}


def main(argv: list[str]) -> int:
    if len(argv) != 1 or not (Path(argv[0]) / "index.html").is_file():
        print("usage: python tools/book_html.py BUILT_HTML_FOLDER (a folder with index.html)", file=sys.stderr)
        return 2
    n = fix_book(Path(argv[0]))
    print(f"book_html: {n} page(s) rewritten under {argv[0]}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
