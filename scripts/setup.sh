#!/usr/bin/env bash
# Fresh Debian 12 machine to first result: install dependencies, build, run `canyon demo`.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
./build/apps/canyon/canyon demo --out out/demo
