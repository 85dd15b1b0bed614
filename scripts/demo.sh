#!/usr/bin/env bash
# Quick start, command 1: set up, build, and run `skelgraph demo` (output in demo_out/).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
exec build/skelgraph demo --out "${1:-demo_out}"
