#!/usr/bin/env bash
# Input for the self-test of no_early_exit_in_pipelines.sh: line 5 must be reported, line 6 must not.
set -euo pipefail
libraries=$(ldd /bin/true)  # | grep -q in a comment is fine
if ldd /bin/true | grep -q libc; then echo found; fi
if [[ $libraries == *libc* ]]; then echo found; fi
