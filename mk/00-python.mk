# The Python tools run in a virtual environment under build/, built from the
# one pinned requirements file. `make venv` makes it; the targets that need
# Python depend on its stamp.
REQS := tools/requirements.txt

$(VENV)/.stamp: $(REQS)
	$(PYTHON) -m venv $(VENV)
	$(VENV)/bin/pip install -q -r $(REQS)
	touch $@

.PHONY: venv
venv: $(VENV)/.stamp
