#!/usr/bin/env bash
# The usage errors of scripts/test.sh (README command 2): each exits 2 with a message naming the bad
# argument or variable and what was expected, before anything is installed or built.
# Usage: tests/scripts/test_sh_usage_test.sh PATH/TO/scripts/test.sh
set -uo pipefail
script=$1
failures=0
# expect_usage_error DESCRIPTION EXPECTED-MESSAGE COMMAND...
expect_usage_error() {
  local description=$1 expected=$2 output rc
  shift 2
  output=$("$@" 2>&1)
  rc=$?
  if [[ $rc != 2 ]]; then
    echo "FAIL ($description): exit $rc, expected 2; output: $output"
    failures=$((failures + 1))
  elif [[ $output != *"$expected"* ]]; then
    echo "FAIL ($description): output '$output' does not contain '$expected'"
    failures=$((failures + 1))
  elif [[ $output == *"=="* ]]; then
    echo "FAIL ($description): a phase started: $output"
    failures=$((failures + 1))
  else
    echo "ok ($description)"
  fi
}
expect_usage_error "unknown argument" "test.sh: unknown argument '--fast', expected --quick or --help" \
  bash "$script" --fast
expect_usage_error "bad CTOPT_SANITIZE_LINE_TABLES" \
  "test.sh: CTOPT_SANITIZE_LINE_TABLES='yes', expected 0 or 1" \
  env CTOPT_SANITIZE_LINE_TABLES=yes bash "$script"
help=$(bash "$script" --help 2>&1)
if [[ $? != 0 || $help != *"CTOPT_SANITIZE_LINE_TABLES=1"* || $help != *"--quick"* ]]; then
  echo "FAIL (--help): expected exit 0 and the phases with --quick and CTOPT_SANITIZE_LINE_TABLES; got: $help"
  failures=$((failures + 1))
else
  echo "ok (--help)"
fi
exit $((failures > 0))
