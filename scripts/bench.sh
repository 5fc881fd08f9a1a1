#!/usr/bin/env bash
# make bench: every package's benchmark writes a JSON object of "area.key": number to
# results/bench/<name>.json; this merges them into results/bench.json.
set -euo pipefail
cd "$(dirname "$0")/.."
py=$PWD/.venv/bin/python3
mkdir -p results/bench
shopt -s nullglob
benches=(src/*/bench/bench_*.py)
[ ${#benches[@]} -gt 0 ] || { echo "bench: no benchmarks yet (src/*/bench/bench_*.py)"; exit 0; }
for b in "${benches[@]}"; do
  name=$(basename "$b" .py)
  echo "bench: $b"
  "$py" "$b" --out "results/bench/${name#bench_}.json"
done
"$py" - <<'PY'
import glob, json
merged = {}
for path in sorted(glob.glob('results/bench/*.json')):
    with open(path) as f:
        merged.update(json.load(f))
with open('results/bench.json', 'w') as f:
    json.dump(merged, f, indent=2, sort_keys=True)
print(json.dumps(merged, indent=2, sort_keys=True))
PY
echo "bench: wrote results/bench.json"
