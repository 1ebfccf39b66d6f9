# The two commands of the README: `make book` and `make test`. Both create .venv first.
PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed
# MathJax 3 for the offline book, from npm, kept out of every _static folder (see _config.yml).
MATHJAX_VERSION := 3.2.2
MJ_SRC  := $(VENV)/mathjax/node_modules/mathjax/es5
MATHJAX := $(VENV)/mathjax/extra/_mathjax/tex-chtml.js
NOTEBOOKS := $(shell find book -name '*.ipynb' -not -path '*/.ipynb_checkpoints/*' -not -path '*/_build/*' 2>/dev/null | sort)

.PHONY: test lint unit nbval book book-student lab venv benchmarks clean mathjax browser notebooks html app pdf poppler \
	assignments grade bwrap slides revealjs screenshots

venv: $(STAMP)

$(STAMP): requirements.txt pyproject.toml
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -r requirements.txt
	$(PY) -m pip install --quiet --no-deps --no-build-isolation -e .
	touch $(STAMP)

test: lint browser poppler bwrap revealjs html assignments unit nbval

# Static checks (pyproject.toml configures each): ruff lint and format over the library, tests,
# benchmarks, tools and the book's notebooks; vulture (dead code); mypy over the library.
LINTED := fruitarm tests benchmarks tools conftest.py $(NOTEBOOKS)
lint: $(STAMP)
	$(VENV)/bin/ruff check $(LINTED)
	$(VENV)/bin/ruff format --check $(LINTED)
	$(VENV)/bin/vulture
	$(VENV)/bin/mypy

# The book's HTML from the committed notebook outputs, for the tests of the built book.
html: $(STAMP) $(MATHJAX)
	$(PY) tools/build_html.py

unit: $(STAMP)
	$(PY) -m pytest -q tests fruitarm

nbval: $(STAMP)
ifneq ($(strip $(NOTEBOOKS)),)
	$(PY) -m pytest -q -p no:cacheprovider --nbval $(if $(wildcard book/nbval_sanitize.cfg),--nbval-sanitize-with book/nbval_sanitize.cfg) $(NOTEBOOKS)
else
	@echo "no notebooks yet: nbval skipped"
endif

book: $(STAMP) $(MATHJAX)
	$(VENV)/bin/jupyter-book build --all -W -n --keep-going .

# The student edition: the same book without solutions, from the committed outputs, in
# _build/student/html (tests/test_book_student.py checks it).
book-student: $(STAMP) $(MATHJAX)
	$(PY) tools/build_student.py

# The assignments of chapters 2-6 from the exercise pages (otter-grader, pinned in
# requirements.txt): _build/assignments/<chapter>/student/ (the blank notebook) and autograder/
# (hidden tests with points, the Gradescope zip). `make assignments CHAPTERS="ch3 ch4"` for some.
CHAPTERS ?= ch2 ch3 ch4 ch5 ch6
assignments: $(STAMP)
	$(PY) tools/build_assignments.py $(CHAPTERS)

# Grade the notebooks <student>.ipynb of SUBMISSIONS into OUT/grades.csv and OUT/feedback/, each
# in a bubblewrap sandbox (read-only filesystem but its temporary folder, no network) with a
# time limit (TIMEOUT seconds a notebook) and a memory limit (MEMORY MB); ROSTER= names the
# students who submitted nothing; JOBS= grades several at once. Offline, no Docker.
TIMEOUT ?= 120
MEMORY  ?= 3000
JOBS    ?= 1
grade: $(STAMP) bwrap
	@test -n "$(ASSIGNMENT)" -a -n "$(SUBMISSIONS)" -a -n "$(OUT)" || \
	  { echo "usage: make grade ASSIGNMENT=ch4 SUBMISSIONS=DIR OUT=DIR2 [TIMEOUT=120]" >&2; exit 2; }
	@test -f _build/assignments/$(ASSIGNMENT)/autograder/questions.json || \
	  $(PY) tools/build_assignments.py $(ASSIGNMENT)
	$(PY) tools/grade.py $(ASSIGNMENT) $(SUBMISSIONS) $(OUT) --timeout $(TIMEOUT) \
	  --memory $(MEMORY) --jobs $(JOBS) $(if $(ROSTER),--roster $(ROSTER))

# The grader's sandbox: Debian's bubblewrap, installed when missing and we are root.
bwrap:
	@if ! command -v bwrap >/dev/null; then \
	  if [ "$$(id -u)" = 0 ]; then apt-get update && apt-get install -y bubblewrap; \
	  else echo "bwrap: bubblewrap is missing and we are not root: the grading tests skip"; fi; \
	fi

# The lecture slides: one reveal.js deck per chapter from the cells tagged `slide`, into
# _build/slides, served on http://127.0.0.1:$(SLIDES_PORT)/ only (reveal.js from npm, pinned).
REVEAL_VERSION := 5.2.1
REVEAL_JS := $(VENV)/revealjs/node_modules/reveal.js/dist/reveal.js
SLIDES_PORT ?= 8766
revealjs: $(REVEAL_JS)

$(REVEAL_JS):
	mkdir -p $(VENV)/revealjs
	cd $(VENV)/revealjs && npm install --no-audit --no-fund --no-save --silent reveal.js@$(REVEAL_VERSION)

slides: $(STAMP) $(MATHJAX) $(REVEAL_JS)
	$(PY) tools/build_slides.py
	@echo "slides on http://127.0.0.1:$(SLIDES_PORT)/ (Ctrl-C stops)"
	$(PY) -m http.server --bind 127.0.0.1 --directory _build/slides $(SLIDES_PORT)

# JupyterLab on this machine only, in the notebooks' folder, with the .venv kernel (its python3),
# no extension manager going to PyPI; --allow-root only when run as root (e.g. in a container).
lab: $(STAMP)
	$(VENV)/bin/jupyter lab --ServerApp.ip=127.0.0.1 --ServerApp.open_browser=False \
	  --ServerApp.root_dir=book --MappingKernelManager.default_kernel_name=python3 \
	  --LabApp.extension_manager=readonly $(if $(filter 0,$(shell id -u)),--allow-root)

mathjax: $(MATHJAX)

$(MATHJAX):
	mkdir -p $(VENV)/mathjax
	cd $(VENV)/mathjax && npm install --no-audit --no-fund --no-save --silent mathjax@$(MATHJAX_VERSION)
	rm -rf $(VENV)/mathjax/extra
	mkdir -p $(VENV)/mathjax/extra/_mathjax/output/chtml/fonts $(VENV)/mathjax/extra/_mathjax/input/tex
	cp -r $(MJ_SRC)/output/chtml/fonts/woff-v2 $(VENV)/mathjax/extra/_mathjax/output/chtml/fonts/
	cp -r $(MJ_SRC)/input/tex/extensions $(VENV)/mathjax/extra/_mathjax/input/tex/
	cp $(MJ_SRC)/tex-chtml.js $(MATHJAX)

# The browser test's set-up: Debian's chromium (installed when missing and we are root) and MathJax.
browser: $(STAMP) $(MATHJAX)
	@if [ ! -x /usr/bin/chromium ]; then \
	  if [ "$$(id -u)" = 0 ]; then apt-get update && apt-get install -y chromium; \
	  else echo "browser: /usr/bin/chromium is missing and we are not root: tests/test_browser.py will skip"; fi; \
	fi

# Debian's poppler-utils (pdftotext, pdfimages, pdfinfo: the tests of the PDF read it with them),
# installed when missing and we are root, like chromium.
poppler:
	@if ! command -v pdftotext >/dev/null; then \
	  if [ "$$(id -u)" = 0 ]; then apt-get update && apt-get install -y poppler-utils; \
	  else echo "poppler: pdftotext is missing and we are not root: tests/test_book_pdf.py will skip"; fi; \
	fi

# The whole book as one PDF, offline (tools/build_pdf.py): the single-page HTML build of the
# committed outputs printed by the headless Chromium, in _build/pdf/fruitarm.pdf and in the HTML
# build's downloads (_build/html/_downloads/fruitarm.pdf, linked from the front page).
pdf: browser poppler
	$(PY) tools/build_pdf.py

# Re-execute the notebooks in place (commit them with their outputs; nbval checks they reproduce).
notebooks: $(STAMP)
	$(PY) tools/run_notebooks.py

# The Fruit Picking Arm Designer in the browser, on http://127.0.0.1:$(PORT)/ only.
PORT ?= 8765
app: $(STAMP)
	$(PY) -m fruitarm app --port $(PORT)

# benchmarks/pin_cpp.py first builds the C++ Pinocchio loop (g++ against the pin and cmeel-eigen
# wheels' headers; skipped with a line saying so where g++ is missing); kernels.py times against it.
benchmarks: $(STAMP)
	$(PY) benchmarks/pin_cpp.py --build
	for b in benchmarks/*.py; do echo "== $$b"; $(PY) $$b; done

# The app screenshots chapter 5 shows: the browser tests take them into tests/artifacts/ (a test
# writes nothing outside what it creates); this copies them into the book.
screenshots: $(STAMP) browser
	$(PY) -m pytest -q tests/test_app_pages.py -k "desktop_views or phone_layout"
	cp tests/artifacts/app_screenshot.png tests/artifacts/app_phone.png book/images/

clean:
	rm -rf _build
