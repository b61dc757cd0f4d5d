#!/usr/bin/env bash
# FuzzSeeds.*: the message fuzzers' seed corpora are what make_message_seeds.py
# writes for the message types as this build has them, no more and no less. A
# seed written before a type changed fails at the fingerprint and exercises
# nothing past it; a crashing input kept by hand would not be made again.
#   check_message_seeds.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$1 source=$2
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
/usr/bin/python3 "$source/tests/fuzz/make_message_seeds.py" "$build" "$out"
stale=0
while IFS= read -r -d '' made; do
  rel=${made#"$out/"}
  if ! cmp -s "$made" "$source/tests/fuzz/corpus/$rel"; then
    echo "tests/fuzz/corpus/$rel is not what make_message_seeds.py writes for these message types" >&2
    stale=1
  fi
done < <(find "$out" -type f -print0)
for harness in "$out"/*/; do
  harness=$(basename "$harness")
  for kept in "$source/tests/fuzz/corpus/$harness"/*; do
    [[ -e $out/$harness/$(basename "$kept") ]] && continue
    echo "tests/fuzz/corpus/$harness/$(basename "$kept") is not written by make_message_seeds.py: add it there" >&2
    stale=1
  done
done
if ((stale)); then
  echo "write them again: tests/fuzz/make_message_seeds.py $build" >&2
  exit 1
fi
echo "every message seed is as make_message_seeds.py writes it ($(find "$out" -type f | wc -l) files)"
