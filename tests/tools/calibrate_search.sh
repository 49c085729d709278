#!/bin/bash
# The strength-calibration search on synthetic responses and its bad input (calibrate_search.py,
# which says what each case checks and why its tolerance holds).
set -eu
exec /usr/bin/python3 "$2/tests/tools/calibrate_search.py" "$2" "$1"
