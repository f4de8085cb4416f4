#!/bin/sh
# Timed CLI runs of the feature constraints (bench/RESULTS.md, "Feature constraints through the
# coarse-to-fine scheme"): each pair through globe morph with the shipped features, one JSON
# report per pair in OUT (default /tmp/globe-features). Needs ../shared/models and a build in
# build/. Usage: bench/features/run.sh [OUT]
set -eu
here=$(cd "$(dirname "$0")/../.." && pwd)
globe="$here/build/bin/globe"
models="${GLOBE_SHARED_MODELS:-$here/../../shared/models}"
out="${1:-/tmp/globe-features}"
mkdir -p "$out"
for pair in "horse camel" "cow horse" "cow camel"; do
  set -- $pair
  nice "$globe" morph "$models/$1.obj" "$models/$2.obj" -n 32 --effort 0 --frames 2 \
    -o "$out/$1-$2" --features "$here/data/features/$1.txt" "$here/data/features/$2.txt" \
    --json --quiet > "$out/$1-$2.json"
  /usr/bin/python3 - "$out/$1-$2.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
for m in r["models"]:
    c = m.get("constrain", {})
    print(m["name"].split("/")[-1], "param %.1f s" % m.get("seconds_param", 0),
          "constrain %.1f s" % c.get("seconds", 0),
          "ratio %.3f" % (m["stretch_efficiency"] / m["stretch_efficiency_free"]),
          "free %.4f constrained %.4f" % (m["stretch_efficiency_free"], m["stretch_efficiency"]),
          "max error %.2g" % c.get("feature_max_error", 0))
PY
done
