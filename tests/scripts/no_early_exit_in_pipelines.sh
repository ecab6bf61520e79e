#!/usr/bin/env bash
# Fails, naming file and line, on a pipeline whose last command can exit before reading all of its
# input — `| grep -q`, `| grep -m N`, `| head` — in a script that sets `-o pipefail`.
#
# Why: when the reader exits early, the writer's next write gets SIGPIPE, the writer exits 141, and
# pipefail turns the pipeline's status into a failure — at random, more often on a busy host. That is
# how `ldd consumer | grep -q cholmod` in scripts/consumer-check.sh failed a CI run while ldd's output
# did name libcholmod. Capture the output first (`out=$(cmd)`, then `[[ $out == *x* ]]` or
# `grep -q x <<<"$out"`), or read it all (`sed -n 1p` instead of `head -1`).
#
# Usage: no_early_exit_in_pipelines.sh FILE...   (exit 0 clean, 1 on a finding, 2 on a usage error)
set -euo pipefail
if (($# == 0)); then
  echo "usage: no_early_exit_in_pipelines.sh FILE..." >&2
  exit 2
fi
pattern='\|[[:space:]]*(grep[[:space:]]+(-[A-Za-z]*[qm]|--quiet|--max-count)|head([[:space:]]|$))'
found=0
for file in "$@"; do
  if [[ ! -r $file ]]; then
    echo "no_early_exit_in_pipelines: cannot read '$file'" >&2
    exit 2
  fi
  grep -q -- 'pipefail' "$file" || continue  # a file, not a pipe: no race here
  lineno=0
  while IFS= read -r line || [[ -n $line ]]; do
    lineno=$((lineno + 1))
    code=${line%%#*}  # a comment may describe the pattern
    if [[ $code =~ $pattern ]]; then
      echo "$file:$lineno: '${BASH_REMATCH[0]}' ends a pipeline early under pipefail (SIGPIPE race): $line"
      found=1
    fi
  done <"$file"
done
exit "$found"
