#!/usr/bin/env bash
# The topics table of docs/telemetry.md (between <!-- topics:begin --> and
# <!-- topics:end -->) is the one ddmr-topics-table prints from lib/telemetry's table.
# Usage: topics_doc_test.sh TOPICS_TABLE DOC
set -uo pipefail
tool=$1
doc=$2
grep -q '^<!-- topics:begin -->$' "$doc" && grep -q '^<!-- topics:end -->$' "$doc" ||
  { echo "FAIL: $doc has no <!-- topics:begin --> / <!-- topics:end --> markers"; exit 1; }
if ! diff -u --label "$doc (between the topics markers)" --label "ddmr-topics-table" \
    <(sed -n '/^<!-- topics:begin -->$/,/^<!-- topics:end -->$/p' "$doc" | sed '1d;$d') \
    <("$tool"); then
  echo "FAIL: the topics table in $doc differs from lib/telemetry's (topics.hpp);"
  echo "      replace the block between the markers with the output of $tool"
  exit 1
fi
echo "ok: the topics table in $doc is lib/telemetry's"
