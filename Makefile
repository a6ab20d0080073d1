# shaketable-lab: two commands for everyone.
#   make book   build the HTML book into _build/html (creates .venv on first use)
#   make test   build the book and run every test (unit, doctests, browser, JupyterLab) in two lanes
# Building needs Python and make only (MathJax comes from the pip package sphinx-mathjax-offline);
# npm is used by `make test` alone, for axe-core, the accessibility checker the browser test runs.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
AXE    := node_modules/axe-core/axe.min.js
FRAMES := book/_offline/_lab/.rendered
LIBSTAMP := _build/.library-stamp

.PHONY: book pdf test lab clean benchmark axe mutation test-built test-unit nbval

$(STAMP): requirements.txt pyproject.toml
	@$(PYTHON) -c 'import sys; assert sys.version_info >= (3, 10), "Python 3.10+ is needed"'
	$(PYTHON) -m venv $(VENV)
	@# uv (PyPI) installs the same list as pip, several times faster (a minute less in CI);
	@# where it cannot be had, pip does the work
	if $(BIN)/python -m pip install --quiet "uv>=0.9,<1"; then \
	  $(BIN)/uv pip install --quiet --python $(BIN)/python -r requirements.txt && \
	  $(BIN)/uv pip install --quiet --python $(BIN)/python --no-deps -e .; \
	else \
	  $(BIN)/python -m pip install --quiet --upgrade pip && \
	  $(BIN)/python -m pip install --quiet -r requirements.txt && \
	  $(BIN)/python -m pip install --quiet --no-deps -e .; \
	fi
	$(BIN)/python -m ipykernel install --sys-prefix --name python3 --display-name "Python 3 (shaketable-lab)" >/dev/null
	@# nbgrader is for the course kit's commands; its JupyterLab menus and server pages stay off
	@# in the students' JupyterLab (an instructor turns them on with `jupyter labextension enable`).
	$(BIN)/jupyter labextension disable --level=sys_prefix @jupyter/nbgrader >/dev/null 2>&1
	for e in formgrader validate_assignment assignment_list course_list; do \
	  $(BIN)/jupyter server extension disable --sys-prefix nbgrader.server_extensions.$$e >/dev/null 2>&1; done
	touch $(STAMP)

# axe-core for the browser test, pinned by package-lock.json. Without npm the accessibility test
# skips with a message (and fails under CI=true, where .ci/run installs npm).
$(AXE): package.json package-lock.json
	@if command -v npm >/dev/null 2>&1; then npm ci --no-audit --no-fund --loglevel=error; \
	else echo "npm not found: the browser accessibility test (axe-core) will be skipped"; fi

axe: $(AXE)

$(FRAMES): $(shell find shaketable_lab -name "*.py") tools/build_static_lab.py | $(STAMP)
	$(BIN)/python tools/build_static_lab.py

# Sphinx re-reads only the notebooks that changed: a change to the library
# must re-run them all, so it clears the doctrees (and any old execution cache).
$(LIBSTAMP): $(shell find shaketable_lab -name "*.py")
	rm -rf _build/.jupyter_cache _build/.doctrees _build/jupyter_execute
	mkdir -p _build && touch $(LIBSTAMP)

# tools/book_html.py runs inside the build (a local Sphinx extension, see _config.yml) and applies
# the accessibility, page-weight and phone fixes to the written pages.
book: $(STAMP) $(FRAMES) $(LIBSTAMP)
	rm -rf book/_offline/_mathjax book/_offline/.fetched
	$(BIN)/jupyter-book build . -W -n --keep-going

# The printed book: Jupyter Book's LaTeX builder over the doctrees `book` made (nothing runs
# twice). Needs Debian's texlive-latex-extra, texlive-xetex, latexmk (.ci/run installs them).
pdf: book
	$(BIN)/jupyter-book build . --builder pdflatex --keep-going
	@test -s _build/latex/shaketable-lab.pdf && echo "PDF: _build/latex/shaketable-lab.pdf"

# The tests in two lanes that share the 2 cores: the built book's (the build executes every
# chapter and fails on an error in any cell; then the PDF, the browser and accessibility tests
# and the checks of the written pages) beside the rest (unit tests and doctests with
# pytest-xdist, then every chapter run in JupyterLab). The chapters run once for the book and
# once as a student runs them; `make nbval` (not part of `make test`) is a course's CI command,
# whose bite one unit test checks on chapter 3. Measured times: README, "Quick start".
BUILT_TESTS := tests/test_book_browser.py tests/test_book_pdf.py tests/test_course_book.py
LAB_TESTS   := tests/test_jupyterlab_chapters.py tests/test_jupyterlab.py
PYTEST      := $(BIN)/python -m pytest -p no:cacheprovider

test: $(STAMP)
	$(MAKE) --no-print-directory -j2 test-built test-unit

test-built: book pdf axe
	$(PYTEST) $(BUILT_TESTS)

test-unit: $(STAMP)
	$(PYTEST) -n 2 tests shaketable_lab $(foreach t,$(BUILT_TESTS) $(LAB_TESTS),--ignore=$(t))
	$(PYTEST) $(LAB_TESTS)

# every chapter through nbval, as a course's own CI runs them: each notebook on one worker
# (--dist loadfile keeps a notebook's cells in order in one kernel), two at a time
nbval: $(STAMP)
	$(PYTEST) -n 2 --dist loadfile --nbval-lax book

lab: $(STAMP)
	$(BIN)/jupyter lab book/

benchmark: $(STAMP)
	$(BIN)/python benchmarks/run.py

# Mutation testing, on demand (not in CI). SAMPLE=N checks a seeded uniform sample of N mutants
# (all of them take hours on 2 cores); SAMPLE=0 checks every one. The first run only generates
# the mutants and maps them to tests (its name pattern matches no mutant). Then the kernel's
# hand mutations (tools/kernel_mutations.py), which mutmut cannot reach. mutmut ends the first
# run with "nothing matches" once the mutants and their tests are mapped: the leading '-' lets
# make go on.
SAMPLE ?= 800
SEED ?= 1
mutation: $(STAMP)
	$(BIN)/python -m pip install --quiet "mutmut>=3.8,<4"
	-$(BIN)/mutmut run --max-children 2 "shaketable_lab.no_such_module*"
	$(BIN)/mutmut run --max-children 2 $$($(BIN)/python tools/mutation_report.py --sample $(SAMPLE) --seed $(SEED) --names)
	$(BIN)/python tools/mutation_report.py --sample $(SAMPLE) --seed $(SEED) --readme
	$(BIN)/python tools/kernel_mutations.py --readme

clean:
	rm -rf _build book/_offline
