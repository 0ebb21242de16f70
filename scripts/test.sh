#!/usr/bin/env bash
# Set up a fresh Debian 12 machine and run the test suite:
#   bash scripts/test.sh
# Installs the Debian packages (scripts/install-deps.sh), builds the Release preset and runs
# ctest by label: gpu (skipped without a GPU), slow, unit, then verification. SPH_TEST_LABELS overrides the label list
# (with the label paraview in it, ParaView is installed too: install-deps.sh --with-paraview).
set -euo pipefail
cd "$(dirname "$0")/.."
# The gpu label runs first: without a GPU its tests skip with the reason, and the run ends on
# the labels whose tests execute here.
labels=${SPH_TEST_LABELS:-"gpu slow unit verification"}
if [[ " ${labels} " == *" paraview "* ]]; then
  bash scripts/install-deps.sh --with-paraview
else
  bash scripts/install-deps.sh
fi
jobs=$(nproc)
cmake --preset default
cmake --build --preset default -j "$jobs"
status=0
ran=0
for label in $labels; do
  count=$(ctest --preset default -N -L "^${label}\$" | sed -n 's/^Total Tests: //p')
  if [[ "${count:-0}" -eq 0 ]]; then
    echo "=== label ${label}: none registered in this build ==="
    continue
  fi
  echo "=== ctest -L ^${label}\$ (${count} tests) ==="
  ctest --preset default -L "^${label}\$" -j "$jobs" || status=1
  ran=$((ran + count))
done
echo "=== ${ran} tests registered under the labels ${labels}; exit status ${status} ==="
exit $status
