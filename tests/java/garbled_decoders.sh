#!/usr/bin/env bash
# Compiles tests/java/GarbledDecoders.java against the build's troupe_lcm.jar and
# runs it on a 32 MB heap (a decoder that trusts a garbled count runs out of it).
#   garbled_decoders.sh BUILD_DIR
set -euo pipefail
build=$1
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
cp="/usr/share/java/lcm.jar:$build/share/troupe_lcm.jar"
javac -nowarn -d "$dir" -cp "$cp" "$here/GarbledDecoders.java"
java -Xmx32m -cp "$cp:$dir" GarbledDecoders "$build/share/troupe_lcm.jar"
