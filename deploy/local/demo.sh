#!/usr/bin/env bash
# Installs what is needed, builds, and runs the demo on this machine:
# evaluates the sample creatures, evolves walkers in one Training Ground,
# then runs the main job, experiments/demo.toml, with `morphogrid run`
# (Tier-1 walkers promoted into a pool, Tier-2 light-following grounds
# with vision seeded from it; a few minutes on 2 cores) and ends by
# printing the paths of its fitness plot and of a time-lapse SVG of the
# best Tier-2 creature. Output goes to out/demo/.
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

echo "== evolving walkers in one ground: population 30, 150 tournaments of 5 s walks"
"$MG" evolve --task walk --population 30 --tournaments 150 --seed 1 --eval-seconds 5 \
  --save-best "$OUT/best-walker.json" --json > "$OUT/evolve-walk.json"
python3 - "$OUT/evolve-walk.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
print(f"initial best {r['initial_best']:.3f} m -> final best {r['final_best']:.3f} m, "
      f"final mean {r['final_mean']:.3f} m, digest {r['digest']}")
PY
echo "best walker: $OUT/best-walker.json"
"$MG" eval "$OUT/best-walker.json" --task walk --eval-seconds 5

echo "== the demo: experiments/demo.toml (Tier-1 walkers -> pool -> Tier-2 light following, svd+svaz and sva+svd)"
# A fresh database each time (run the same command again to resume an
# interrupted run instead). A coordinator and one worker process per core,
# over loopback DDS; --http would serve the dashboard as well.
rm -f "$OUT/demo.db" "$OUT/demo.db-wal" "$OUT/demo.db-shm"
"$MG" run experiments/demo.toml --db "$OUT/demo.db"

echo "== what it made"
"$MG" status --db "$OUT/demo.db"
PLOT="$OUT/demo-fitness.svg"
LAPSE="$OUT/demo-best-tier2.svg"
"$MG" plot --db "$OUT/demo.db" --out "$OUT/demo-fitness.png" --by vision
test -s "$PLOT" && test -s "$LAPSE"
echo "database:   $OUT/demo.db (docs/schema.md), digest $("$MG" digest --db "$OUT/demo.db")"
echo "dashboard:  $MG coordinator --db $OUT/demo.db --serve --http 127.0.0.1:8080"
echo "fitness plot:                      $PLOT (and $OUT/demo-fitness.png)"
echo "time-lapse of the best Tier-2 creature: $LAPSE"
