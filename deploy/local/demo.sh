#!/usr/bin/env bash
# Installs what is needed, builds, and runs the demo on this machine:
# evaluates the sample creatures, evolves walkers in one Training Ground,
# then runs the two-tier smoke topology (Tier-1 walkers promoted into a
# pool, a Tier-2 light-following ground seeded from it) with `morphogrid
# run` and prints its database digest. Output goes to out/demo/.
set -euo pipefail
cd "$(dirname "$0")/../.."
./deploy/local/deps.sh
./deploy/local/build.sh ci
MG=./build/ci/cli/morphogrid
OUT=out/demo
mkdir -p "$OUT"

echo "== sample creatures, 10 s walk"
for g in experiments/genomes/*.json; do
  printf '%-40s ' "$g"
  "$MG" eval "$g" --task walk
done

echo "== a random Tier-1 genome"
"$MG" random-genome --seed 7 > "$OUT/random-7.json"
"$MG" eval "$OUT/random-7.json" --task walk

echo "== evolving walkers: population 40, 300 tournaments of 5 s walks"
"$MG" evolve --task walk --population 40 --tournaments 300 --seed 1 --eval-seconds 5 \
  --save-best "$OUT/best-walker.json" --json > "$OUT/evolve-walk.json"
python3 - "$OUT/evolve-walk.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
print(f"initial best {r['initial_best']:.3f} m -> final best {r['final_best']:.3f} m, "
      f"final mean {r['final_mean']:.3f} m, digest {r['digest']}")
PY
echo "best walker: $OUT/best-walker.json"
"$MG" eval "$OUT/best-walker.json" --task walk --eval-seconds 5

echo "== two-tier topology: experiments/smoke.toml"
rm -f "$OUT/smoke.db" "$OUT/smoke.db-wal" "$OUT/smoke.db-shm"
"$MG" run experiments/smoke.toml --db "$OUT/smoke.db"
echo "database: $OUT/smoke.db (docs/schema.md), digest $("$MG" digest --db "$OUT/smoke.db")"
