#!/usr/bin/env bash
# The whole test suite: install dependencies if missing, build, run every test (CTest).
# Tests that need the shared real data ($CANYON_DATA, default ../shared/data) skip with
# "skipped: data not found" when it is absent.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
cd build
ctest --output-on-failure -j2 --timeout 600
