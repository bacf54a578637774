#!/usr/bin/env bash
# The side-by-side run's two Python environments, versions pinned:
# .venv (as .ci/run makes it): Pinocchio for the independent checker;
# .venv-mplib: MPLib 0.2.1 (needs NumPy < 2, which Pinocchio 4.1.0 does not take) and OMPL.
set -euo pipefail
cd "$(dirname "$0")/../.."
PIP=(pip install --quiet --disable-pip-version-check)
[[ -x .venv/bin/python ]] || python3 -m venv .venv
.venv/bin/"${PIP[@]}" "pin==4.1.0" "pyyaml==6.0.5"
[[ -x .venv-mplib/bin/python ]] || python3 -m venv .venv-mplib
.venv-mplib/bin/"${PIP[@]}" "mplib==0.2.1" "numpy==1.26.4" "toppra==0.6.10" "ompl==2.0.1" "pyyaml==6.0.5"
.venv/bin/python -c "import pinocchio; print('pinocchio', pinocchio.__version__)"
.venv-mplib/bin/python -c "import mplib, ompl.geometric; print('mplib', mplib.__version__, 'and ompl')"
