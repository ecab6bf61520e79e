#!/usr/bin/env bash
# Builds the API reference from the public headers with Doxygen (docs/Doxyfile) into
# build/docs/api and checks the documentation: prints the number of Doxygen warnings (an
# undocumented public entity, a malformed doc comment) and the warnings themselves, and exits 1 if
# there is any, 0 otherwise. Needs doxygen (scripts/install-deps.sh installs it).
set -euo pipefail
cd "$(dirname "$0")/.."
if ! command -v doxygen >/dev/null; then
  echo "api-docs: doxygen not found (bash scripts/install-deps.sh installs it)" >&2
  exit 1
fi

out=build/docs
log="$out/doxygen-warnings.log"
mkdir -p "$out"
rm -rf "$out/api" "$log"

# docs/Doxyfile plus the output locations (the only settings that depend on the build tree).
{
  cat docs/Doxyfile
  echo "OUTPUT_DIRECTORY = $out"
  echo "HTML_OUTPUT = api"
  echo "WARN_LOGFILE = $log"
} | doxygen -

warnings=0
if [ -s "$log" ]; then warnings=$(grep -cE 'warning:|error:' "$log" || true); fi
echo "api-docs: $warnings Doxygen warnings"
if [ "$warnings" -ne 0 ] || [ -s "$log" ]; then
  sed "s|^$PWD/||" "$log"
  echo "api-docs: FAILED: document the entities named above (see docs/Doxyfile for what is checked);"
  echo "api-docs: the HTML reference as it is: $out/api/index.html"
  exit 1
fi
echo "api-docs: HTML reference in $out/api/index.html"
