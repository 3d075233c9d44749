#!/usr/bin/env bash
# Replace one section of a Markdown file with a command's output:
#   tools/bench_section.sh FILE NAME COMMAND < output
# The section is the text between the lines `<!-- bench:NAME -->` and
# `<!-- /bench:NAME -->`; it becomes a line naming COMMAND and the output in a text
# fence. The markers stay, the rest of FILE is untouched, and FILE is replaced in one
# rename, so an interrupted run leaves it as it was. `make bench` calls this for every
# bench part (see bench_doc in the Makefile): no figure in FILE is copied by hand.
# Exit 2 with one line on stderr when FILE or the section's markers are missing.
set -u
file=$1; name=$2; cmd=$3
if [ ! -f "$file" ]; then
    echo "$0: $file: no such file" >&2; exit 2
fi
begin="<!-- bench:$name -->"; end="<!-- /bench:$name -->"
if [ "$(grep -cxF -- "$begin" "$file")" != 1 ] || [ "$(grep -cxF -- "$end" "$file")" != 1 ]; then
    echo "$0: $file: expected one '$begin' line and one '$end' line" >&2; exit 2
fi
out=$(mktemp "$file.XXXXXX") || exit 3
body=$(mktemp) || { rm -f "$out"; exit 3; }
trap 'rm -f "$out" "$body"' EXIT
{
    printf 'Written by `%s`:\n\n```text\n' "$cmd"
    sed 's/[[:space:]]*$//'
    printf '```\n'
} > "$body"
awk -v begin="$begin" -v end="$end" -v body="$body" '
    $0 == begin { print; while ((getline l < body) > 0) print l; skip = 1; next }
    $0 == end   { skip = 0 }
    !skip       { print }' "$file" > "$out" || exit 3
chmod --reference="$file" "$out" 2>/dev/null
mv "$out" "$file"
