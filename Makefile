# make html  - build the book into _build/html (creates .venv on first use)
# make test  - run the whole test suite
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed

.PHONY: html test lab proofs bench lint clean venv

$(STAMP): requirements.txt pyproject.toml
	@test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -r requirements.txt
	@touch $(STAMP)

venv: $(STAMP)

# The execution cache keys on the chapters' code, not on the library they import: when
# rotations/ changes, drop the cache so that every chapter runs again.
_build/.library-stamp: $(shell find rotations book/_ext -name '*.py')
	rm -rf _build/.jupyter_cache _build/jupyter_execute _build/.doctrees
	@mkdir -p _build && touch $@

# Chapters are executed first on all cores into the cache the build reads (see the script).
html: $(STAMP) _build/.library-stamp
	$(BIN)/python book/_ext/preexecute.py _build/.jupyter_cache
	$(BIN)/jupyter-book build . -W -n --keep-going
	@echo "The book is in _build/html: open $(CURDIR)/_build/html/index.html"

test: $(STAMP)
	$(BIN)/python -m pytest

# JupyterLab also reads the repository's .jupyter/ folder: its labconfig makes jupytext's
# notebook view the default for the chapters' .md files (the reader's own settings still win),
# and its server config keeps jupytext's version out of a chapter saved from the notebook.
# A root user, as in a container, must say --allow-root.
lab: $(STAMP)
	JUPYTER_CONFIG_PATH="$(CURDIR)/.jupyter$${JUPYTER_CONFIG_PATH:+:$$JUPYTER_CONFIG_PATH}" \
	  $(BIN)/jupyter lab $(if $(filter 0,$(shell id -u)),--allow-root) book/

lint: $(STAMP)
	$(BIN)/ruff check .
	$(BIN)/ruff format --check .

clean:
	rm -rf _build

proofs: $(STAMP)
	$(BIN)/python -m rotations.proofs

# sign flips planted in every kernel, one at a time: the catalogue alone must catch 95 %
.PHONY: mutants
mutants: $(STAMP)
	$(BIN)/python -m pytest tests/test_mutants.py -q -s -p no:cacheprovider

# Against scipy and the other libraries of benchmarks/requirements.txt, in one interleaved run.
bench: $(STAMP)
	$(BIN)/python -m pip install --quiet -r benchmarks/requirements.txt
	$(BIN)/python benchmarks/run.py
