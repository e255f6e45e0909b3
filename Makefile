# The powered-RGO thesis workbook. `make figures` then `make test`; see README.md.
SHELL := /bin/bash
.DEFAULT_GOAL := figures
.DELETE_ON_ERROR:

PYTHON_BASE ?= python3
VENV        := .venv
PY          := $(VENV)/bin/python
STAMP       := $(VENV)/.stamp
BUILD       := build
# the venv's own kernelspec comes first, whatever the user has installed elsewhere
export JUPYTER_PATH := $(CURDIR)/$(VENV)/share/jupyter
# the Agg backend is for batch runs only (papermill, pytest); `make lab` must not hand it to its kernels
BATCH       := MPLBACKEND=Agg
PAPERMILL   := $(BATCH) $(PY) -m papermill -k python3 --cwd notebooks --execution-timeout 900 --no-progress-bar --log-level WARNING
# JupyterLab: on notebooks/ by default; LAB_ARGS adds options (the browser test passes --no-browser, a port, a token)
LAB_DIR     ?= notebooks
LAB_ARGS    ?=
ALLOW_ROOT  := $(if $(filter 0,$(shell id -u)),--allow-root,)

# chapter-ordered notebooks, found by name (NN[a-z]_title.ipynb)
NOTEBOOKS   := $(sort $(wildcard notebooks/[0-9][0-9]*.ipynb))
EXECUTED    := $(patsubst notebooks/%.ipynb,$(BUILD)/notebooks/%.ipynb,$(NOTEBOOKS))
PARTS       := $(patsubst notebooks/%.ipynb,$(BUILD)/ledger.d/%.csv,$(NOTEBOOKS))
RGO_SRC     := $(wildcard rgo/*.py) pyproject.toml
DATA_FILES  := $(shell find data -type f -not -name '*.md' 2>/dev/null)

.PHONY: figures test html lab data bench clean distclean venv exercises report

venv: $(STAMP)

# (re)built when missing or when environment.txt or pyproject.toml changes
$(STAMP): environment.txt pyproject.toml
	rm -rf $(VENV)
	$(PYTHON_BASE) -m venv $(VENV)
	$(PY) -m pip install --quiet -r environment.txt
	$(PY) -m pip install --quiet --no-deps -e .
	$(PY) -m ipykernel install --sys-prefix --name python3 --display-name "Python 3 (rgo workbook)" > /dev/null
	touch $@

figures: $(EXECUTED) $(BUILD)/ledger.csv $(BUILD)/REPRODUCING.md

# executed notebooks are results, not intermediates to delete
.SECONDARY: $(EXECUTED)

# one executed notebook per chapter notebook; written under a temporary name and
# renamed on success, so a failed run leaves no output that looks up to date
$(BUILD)/notebooks/%.ipynb: notebooks/%.ipynb $(RGO_SRC) $(DATA_FILES) $(STAMP)
	@mkdir -p $(BUILD)/notebooks
	@echo "papermill $< -> $@"
	@rm -f $@ $(BUILD)/ledger.d/$*.csv $(BUILD)/ledger.csv $(BUILD)/ledger.md
	@$(PAPERMILL) $< $@.tmp.ipynb -p output_dir ../$(BUILD) \
	  || { rm -f $@.tmp.ipynb $(BUILD)/ledger.d/$*.csv; echo "FAILED: $< (see the traceback above)"; exit 1; }
	@mv $@.tmp.ipynb $@

$(BUILD)/ledger.d/%.csv: $(BUILD)/notebooks/%.ipynb
	@test -f $@ || { echo "$< ran but wrote no ledger part $@ (does it end with L.save()?)"; exit 1; }
	@touch $@

$(BUILD)/ledger.csv: $(PARTS)
	$(BATCH) $(PY) -m rgo.ledger gather $(PARTS) --csv $@ --md $(BUILD)/ledger.md

$(BUILD)/REPRODUCING.md: $(BUILD)/ledger.csv
	$(BATCH) $(PY) -m rgo.report --ledger $< --out $@

report: $(BUILD)/REPRODUCING.md

exercises: $(STAMP)
	$(BATCH) $(PY) -m rgo.kit notebooks/exercises --out $(BUILD)/exercises

test: $(STAMP)
	$(BATCH) $(PY) -m pytest

html: figures exercises
	@mkdir -p $(BUILD)/html/exercises
	$(BATCH) $(PY) -m jupyter nbconvert --to html --output-dir $(BUILD)/html --log-level WARN $(EXECUTED)
	$(BATCH) $(PY) -m jupyter nbconvert --to html --output-dir $(BUILD)/html/exercises --log-level WARN $(BUILD)/exercises/*.ipynb
	$(BATCH) $(PY) -m rgo.book $(BUILD)
	@echo "open $(BUILD)/html/index.html"

# the kernels get the inline backend (MPLBACKEND removed from their environment); root may run it (containers)
lab: $(STAMP)
	env -u MPLBACKEND $(PY) -m jupyter lab $(ALLOW_ROOT) $(LAB_ARGS) $(LAB_DIR)

data: $(STAMP)
	$(BATCH) $(PY) -m rgo.synthetic

bench: $(STAMP)
	$(BATCH) $(PY) -m rgo.bench --out $(BUILD)/bench.csv $(NOTEBOOKS)

clean:
	rm -rf $(BUILD)

distclean: clean
	rm -rf $(VENV)
