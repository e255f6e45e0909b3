# The powered-RGO thesis workbook. `make figures` then `make test`; see README.md.
SHELL := /bin/bash
.DEFAULT_GOAL := figures
.DELETE_ON_ERROR:

PYTHON_BASE ?= python3
VENV        := .venv
PY          := $(VENV)/bin/python
STAMP       := $(VENV)/.stamp
BUILD       ?= build
# the venv's own kernelspec comes first, whatever the user has installed elsewhere
export JUPYTER_PATH := $(CURDIR)/$(VENV)/share/jupyter
# the Agg backend is for batch runs only (papermill, pytest); `make lab` must not hand it to its kernels.
# SVG=1 also writes every figure as SVG (rgo.workbook.figures.formats); by default only the PNG is rendered.
# one BLAS thread per process: make -j2 and pytest's two workers already fill both cores, and numpy's small matrices
# lose more to threads fighting over them than they gain (05b: 42.8 s beside another notebook with OpenBLAS's threads,
# 9.6 s with one; the ledger byte-identical either way)
BATCH       := MPLBACKEND=Agg RGO_SVG=$(SVG) OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 MKL_NUM_THREADS=1
# JupyterLab: on notebooks/ by default; LAB_ARGS adds options (the browser test passes --no-browser, a port, a token)
LAB_DIR     ?= notebooks
LAB_ARGS    ?=
ALLOW_ROOT  := $(if $(filter 0,$(shell id -u)),--allow-root,)
# Python keeps its compiled modules (__pycache__, git-ignored) even where the environment says not to
# (PYTHONDONTWRITEBYTECODE=1, as some containers set it): otherwise every kernel compiles rgo from source and every
# pytest worker rewrites every test module's asserts again, about 14 s of make check's 46 s here
unexport PYTHONDONTWRITEBYTECODE
# pytest's workers: the notebook tests run in parallel on the machine's cores
TEST_JOBS   ?= 2

# chapter-ordered notebooks, found by name (NN[a-z]_title.ipynb)
NOTEBOOKS   := $(sort $(wildcard notebooks/[0-9][0-9]*.ipynb))
NAMES       := $(patsubst notebooks/%.ipynb,%,$(NOTEBOOKS))
EXECUTED    := $(patsubst %,$(BUILD)/notebooks/%.ipynb,$(NAMES))
# a chapter on a recording of another rig (rgo.workbook.notebook.OWN_DATA) records no thesis claim: no ledger part
PARTS       := $(patsubst %,$(BUILD)/ledger.d/%.csv,$(filter-out 08_your_recording,$(NAMES)))
RGO_SRC     := $(wildcard rgo/*.py rgo/*/*.py rgo/*/*/*.py) pyproject.toml
DATA_FILES  := $(shell find data -type f -not -name '*.md' 2>/dev/null)

.PHONY: figures test test-deep check mutation html lab lab-student data bench clean distclean venv exercises course report sync FORCE

venv: $(STAMP)

# (re)built when missing or when environment.txt or pyproject.toml changes. rfc3987-syntax (an optional format
# checker of jsonschema, pulled in by jupyter-events' extras, which nothing here validates with) compiles a grammar
# for 2.3 s at every import of nbformat, i.e. in every papermill, nbconvert and JupyterLab start: it is removed.
# The live book's kernel extension (jupyterlite-pyodide-kernel, installed to build the live book, which takes it from
# its wheel) is removed from the venv's JupyterLab, which would load it and log "Shared module @jupyterlite/server
# doesn't exist in shared scope default".
# The kernel logs errors only: its one warning here is ipykernel's notice that a local kernel talks TCP without
# encryption (jupyter_client's default on one machine), which every papermill run would print to the terminal.
define KERNEL_QUIET
import json, pathlib, sys
p = pathlib.Path(sys.prefix, "share", "jupyter", "kernels", "python3", "kernel.json")
k = json.loads(p.read_text())
k["argv"].append("--IPKernelApp.log_level=ERROR")
p.write_text(json.dumps(k, indent=1))
endef
export KERNEL_QUIET

$(STAMP): environment.txt pyproject.toml
	rm -rf $(VENV)
	$(PYTHON_BASE) -m venv $(VENV)
	$(PY) -m pip install --quiet -r environment.txt
	$(PY) -m pip install --quiet --no-deps -e .
	$(PY) -m pip uninstall --quiet --yes rfc3987-syntax lark
	$(PY) -m ipykernel install --sys-prefix --name python3 --display-name "Python 3 (rgo workbook)" > /dev/null
	rm -rf $(VENV)/share/jupyter/labextensions/@jupyterlite
	$(PY) -c "$$KERNEL_QUIET"
	touch $@

SECOND_RUNS := $(BUILD)/notebooks/08_your_recording-exchanger.ipynb
# make -j starts prerequisites in the order listed: the longest runs first (make bench: 05b, 07b, 07a, 06 and 04b
# take 7-10 s, the others 3-5 s), so that two cores do not wait at the end for one long notebook started last
LONGEST     := 05b_orthosis_identification 07b_closed_loop_replay 07a_robustness 06_pole_placement 04b_pi_gains
SCHEDULE    := $(foreach n,$(LONGEST),$(filter $(BUILD)/notebooks/$(n).ipynb,$(EXECUTED))) \
               $(filter-out $(patsubst %,$(BUILD)/notebooks/%.ipynb,$(LONGEST)),$(EXECUTED))
figures: $(SCHEDULE) $(BUILD)/ledger.csv $(BUILD)/REPRODUCING.md $(SECOND_RUNS)
	@$(PY) -m rgo runner summary $(BUILD)

# Chapter 8 a second time, on the heat exchanger (DaISy 97-002), for the book: a linear model that does not validate.
# Its outputs go to $(BUILD)/exchanger/ (the robot arm's figures keep their names); the book shows it as a page of its own.
$(BUILD)/notebooks/08_your_recording-exchanger.ipynb: notebooks/08_your_recording.ipynb data/recordings/exchanger.csv $(RGO_SRC) $(STAMP)
	@$(BATCH) $(PY) -m rgo runner run $< $@ --build $(BUILD)/exchanger --set 'recording="recordings/exchanger.csv"' \
		--set 'columns=["q", "th"]' --set 't_column="ts"'

# executed notebooks are results, not intermediates to delete
.SECONDARY: $(EXECUTED)

# One executed notebook per chapter notebook, by rgo.workbook.runner: written under a temporary name and renamed on success,
# so a failed run leaves no output that looks up to date. Each run also writes $(BUILD)/deps/<name>.mk: the rgo
# modules it imported (directly or through other rgo modules), the data it read and the files it wrote, so that
# touching a module re-runs only the notebooks that use it and a deleted figure or table brings its notebook back.
# A notebook that has not run yet depends on every rgo module and data file.
$(BUILD)/notebooks/%.ipynb: notebooks/%.ipynb $(STAMP)
	@$(BATCH) $(PY) -m rgo runner run $< $@ --build $(BUILD)

$(foreach n,$(NAMES),$(eval $(BUILD)/notebooks/$(n).ipynb: $(if $(wildcard $(BUILD)/deps/$(n).mk),,$(RGO_SRC) $(DATA_FILES))))
-include $(wildcard $(BUILD)/deps/*.mk)
FORCE:

$(BUILD)/ledger.d/%.csv: $(BUILD)/notebooks/%.ipynb
	@test -f $@ || { echo "$< ran but wrote no ledger part $@ (does it end with L.save()?)"; exit 1; }
	@touch $@

# the parts listed longest run first, as $(SCHEDULE): a missing executed notebook (.SECONDARY) is made when a part
# asks for it, so this list, not the one of `figures`, sets the order in which make -j starts the runs
$(BUILD)/ledger.csv: $(patsubst $(BUILD)/notebooks/%.ipynb,$(BUILD)/ledger.d/%.csv,$(filter-out %/08_your_recording.ipynb,$(SCHEDULE)))
	@$(PY) -m rgo ledger gather $(PARTS) --csv $@ --md $(BUILD)/ledger.md --quiet

# the report is written from the ledger and the figures' records (fig_*.json), by rgo/workbook/report.py
$(BUILD)/REPRODUCING.md: $(BUILD)/ledger.csv rgo/workbook/report.py $(EXECUTED)
	@$(PY) -m rgo report --ledger $< --out $@ > /dev/null

report: $(BUILD)/REPRODUCING.md

# the students' versions of the exercises (also written by the book's rule)
KIT         := $(BATCH) $(PY) -m rgo exercises notebooks/exercises --out $(BUILD)/exercises
exercises: $(STAMP)
	$(KIT)

# the assignments as an nbgrader course in $(BUILD)/course/: source/ (with solutions), release/ (for students),
# by nbgrader generate_assignment (rgo.course, which runs nbgrader with the venv's bin on PATH)
# a course directory of the teacher's own (COURSE=dir, anywhere): its source/ copies are never overwritten
# (COURSE_ARGS="--replace NAME" brings the workbook's version of NAME back)
COURSE      ?= $(BUILD)/course
COURSE_ARGS ?=
course: $(STAMP)
	$(BATCH) $(PY) -m rgo course $(COURSE) --src notebooks/exercises $(COURSE_ARGS)

# the fast layer, after every edit: the unit tests, doctests and property tests of rgo, the notebook conventions,
# ruff and the docstring validation; no notebook is executed and nothing needs build/ (pytest markers in
# pyproject.toml: what none of notebook, course, book, browser and property marks)
FAST        := not notebook and not course and not book and not browser and not property
check: $(STAMP)
	@$(BATCH) $(PY) -m pytest -n $(TEST_JOBS) -q -m "$(FAST)"

# the thesis runs are those of `make figures` (brought up to date first, $(TEST_JOBS) notebooks at a time, and not
# paid for twice): the tests check build/, then run every notebook off its defaults, the invalid values, the course
# kit, the unit tests and the browser tests, on $(TEST_JOBS) workers (everything: every layer of `make check` too)
test: $(STAMP)
	@$(MAKE) --no-print-directory -j$(TEST_JOBS) figures BUILD=$(BUILD)
	@$(MAKE) --no-print-directory html BUILD=$(BUILD) > /dev/null
	@$(BATCH) RGO_BUILD=$(abspath $(BUILD)) $(PY) -m pytest -n $(TEST_JOBS) --dist loadgroup

# the property tests (hypothesis) exploring afresh: new examples at every run, ten times as many, a failure replayed
# from build/hypothesis (tests/conftest.py's "deep" profile); not part of make test, which stays derandomized
test-deep: $(STAMP)
	@$(BATCH) RGO_HYPOTHESIS=deep $(PY) -m pytest -n $(TEST_JOBS) -q -p no:cacheprovider -m "not (notebook or course or book or browser)" \
		tests/test_design.py tests/test_ident.py tests/test_robust.py tests/test_sim.py tests/test_margins.py

# mutation testing (rgo.workbook.mutation): mutmut (pinned in environment.txt) changes the methods (rgo/design.py,
# robust.py, ident.py, poly.py, sim.py), the RST layer (rgo/rst.py) and the course (its grading helpers, every
# assignment's grader, the explorer's design path) one fault at a time, a copy per group under
# $(BUILD)/mutation/work, and runs each group's tests (the mutated modules' doctests among them) on each; the score per
# module goes to $(BUILD)/mutation.csv, the survivors with their changes to $(BUILD)/mutation-survivors.md; the
# equivalent mutants are listed, with a reason each, in tests/mutation_equivalents.txt. Not part of make test (about
# an hour on two cores); it fails when a module scores below 85 %.
mutation: $(STAMP)
	@$(BATCH) $(PY) -m rgo mutation --build $(BUILD) --jobs $(TEST_JOBS)

# the book: Sphinx with MyST-NB renders the notebooks make figures executed (without running them again), the
# students' exercises, the report, the ledger, the figure gallery and the API reference (rgo.workbook.book); rebuilt when
# one of them, an rgo module (the API pages) or an exercise changes
BOOK_INPUTS := $(EXECUTED) $(BUILD)/ledger.csv $(BUILD)/REPRODUCING.md $(RGO_SRC) $(wildcard rgo/workbook/_static/*) \
               $(wildcard notebooks/exercises/*.ipynb) README.md
html: $(BUILD)/html/index.html
	@echo "open $(BUILD)/html/index.html"

# then the live book beside it, in $(BUILD)/html/lite (rgo.workbook.lite; its downloads cached in $(BUILD)/lite-cache): where
# it cannot be built, one line says why and the static book stands (make test in CI fails on it)
$(BUILD)/html/index.html: $(BOOK_INPUTS) $(STAMP)
	@$(KIT) > /dev/null
	@$(BATCH) $(PY) -m rgo book $(BUILD) --jobs $(TEST_JOBS)
	@$(PY) -m rgo lite --build $(BUILD) --out $(BUILD)/html/lite --cache $(BUILD)/lite-cache || true

# the kernels get the inline backend (MPLBACKEND removed from their environment); root may run it (containers)
lab: $(STAMP)
	env -u MPLBACKEND $(PY) -m jupyter lab $(ALLOW_ROOT) $(LAB_ARGS) $(LAB_DIR)

# the students' view: the students' versions of the assignments and the explorer (no solutions, no hidden tests) in
# $(BUILD)/student/exercises, in a JupyterLab without nbgrader's menus: its lab extension and its server extensions
# are switched off in a Jupyter config folder of this command's own ($(BUILD)/student/.jupyter, hidden in the file
# browser), which takes precedence over the venv's. From $(BUILD)/student/exercises the notebooks' "../../build" is
# $(BUILD), as it is from notebooks/exercises.
STUDENT_DIR := $(BUILD)/student
STUDENT_CONFIG := $(STUDENT_DIR)/.jupyter
lab-student: $(STAMP)
	@$(BATCH) $(PY) -m rgo exercises notebooks/exercises --out $(STUDENT_DIR)/exercises
	@mkdir -p $(STUDENT_CONFIG)/labconfig
	@echo '{"disabledExtensions": {"@jupyter/nbgrader": true}}' > $(STUDENT_CONFIG)/labconfig/page_config.json
	@echo '{"ServerApp": {"jpserver_extensions": {$(foreach e,formgrader validate_assignment assignment_list course_list,"nbgrader.server_extensions.$(e)": false,) "jupyterlab": true}}}' > $(STUDENT_CONFIG)/jupyter_server_config.json
	env -u MPLBACKEND JUPYTER_CONFIG_DIR=$(abspath $(STUDENT_CONFIG)) $(PY) -m jupyter lab $(ALLOW_ROOT) $(LAB_ARGS) $(STUDENT_DIR)

# each notebook and its text twin (notebooks/text/<name>.py): whichever was edited last updates the other; then
# the parameters cells as the workbook ships them (rgo/workbook/parameters.json: what a run calls the defaults)
sync: $(STAMP)
	$(PY) -m jupytext --sync $(NOTEBOOKS) $(wildcard notebooks/exercises/*.ipynb)
	$(PY) -m rgo parameters notebooks

data: $(STAMP)
	$(BATCH) $(PY) -m rgo data

bench: $(STAMP)
	$(BATCH) $(PY) -m rgo bench --out $(BUILD)/bench.csv $(NOTEBOOKS)

clean:
	rm -rf $(BUILD)

distclean: clean
	rm -rf $(VENV)
