#!/bin/bash
# Usage: contrib/test.sh [ctest arguments]
# Installs what is missing, builds impinge (Release) and runs the whole test
# suite through ctest; exits non-zero if anything fails.
set -e
source "$(dirname "${BASH_SOURCE[0]}")/setup.sh"
impinge_install_packages
impinge_build
cd "$IMPINGE_BUILD"
ctest -j"$IMPINGE_JOBS" --output-on-failure "$@"
