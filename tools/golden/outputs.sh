#!/usr/bin/env bash
# Golden outputs: runs a `twip` binary over every shipped scenario, the comparisons, Monte Carlo
# sweeps (plant, initial-condition, effect and controller keys varied), a region of attraction and
# two identification experiments (`twip excite`),
# and prints one `sha256  path` line per result file (CSV, JSON, TOML, Markdown tables). Two builds
# produce the same results when their manifests are equal:
#
#   tools/golden/outputs.sh OLD_TWIP /tmp/g-old > /tmp/old.txt   (results kept in /tmp/g-old)
#   tools/golden/outputs.sh NEW_TWIP /tmp/g-new > /tmp/new.txt
#   diff /tmp/old.txt /tmp/new.txt && echo identical
#
# Figures (PNG/SVG/GIF) are listed in a second section: their subtitles and styling may change on
# purpose, so a difference there is reported but judged by eye.
set -euo pipefail
dest=$2
here=$(cd "$(dirname "$0")/../.." && pwd)
# Summaries record the command line, so every build runs as `twip` from PATH into the same folder.
out=/tmp/twip-golden
rm -rf "$out" "$dest"
mkdir -p "$out/.bin"
cp "$1" "$out/.bin/twip"
export PATH="$out/.bin:$PATH"
twip=twip
cd "$here"

run() { "$twip" "$@" >/dev/null 2>&1 || echo "exit $? for: $*" >>"$out/failures.txt"; }

for f in scenarios/*.toml; do
  name=$(basename "$f" .toml)
  case "$name" in
    study-*) run simulate "$f" --no-plots --set simulation.duration=3 --out "$out/sim/$name" ;;
    *) run simulate "$f" --no-plots --out "$out/sim/$name" ;;
  esac
done
run simulate scenarios/fig4.toml --no-plots --set plant.body_mass=0.78 --set controller.k=30 \
  --out "$out/sim/fig4-set"

for f in scenarios/compare-*.toml; do
  name=$(basename "$f" .toml)
  "$twip" compare "$f" --controllers all --out "$out/compare/$name" >"$out/compare-$name.md" 2>/dev/null ||
    echo "exit $? for compare $f" >>"$out/failures.txt"
done

vary5=(--vary 'plant.wheel_mass=pct(30)' --vary 'plant.wheel_inertia=pct(30)'
  --vary 'plant.body_mass=pct(30)' --vary 'plant.body_inertia=pct(30)' --vary 'plant.com_distance=pct(30)')
run sweep scenarios/study-montecarlo-paper.toml --runs 200 --seed 1 "${vary5[@]}" --no-plots \
  --out "$out/sweep/paper"
for k in lqr dlqr pole_placement pid pd_fuzzy feedback_linearization takagi_sugeno slotine_li; do
  run sweep scenarios/study-montecarlo-baselines.toml --runs 60 --seed 1 --set controller.kind=$k \
    "${vary5[@]}" --no-plots --set simulation.duration=12 --out "$out/sweep/$k"
done
run sweep scenarios/fig4.toml --runs 40 --seed 3 --vary 'initial.theta=normal(0,0.1)' \
  --vary 'controller.nominal.body_mass=pct(20)' --vary 'controller.time_scale=uniform(10,40)' \
  --vary 'seed=list(1,2,3)' --set simulation.duration=10 --no-plots --out "$out/sweep/mixed"
run sweep scenarios/effect-sensors.toml --runs 30 --seed 2 --vary 'plant.body_mass=pct(30)' \
  --vary 'seed=list(4,5)' --no-plots --out "$out/sweep/sensors"
run sweep scenarios/effect-payload.toml --runs 20 --seed 2 --vary 'plant.com_distance=pct(10)' \
  --no-plots --out "$out/sweep/payload"
run sweep scenarios/study-montecarlo-paper.toml --runs 200 --seed 1 "${vary5[@]}" --no-plots \
  --shard 1/3 --out "$out/sweep/paper-shard1"

run roa scenarios/study-roa.toml --theta0=-1.2:1.2:9 --theta-dot0=-6:6:7 --no-plots \
  --controllers adaptive_robust_fuzzy,fuzzy,robust,slotine_li,lqr,dlqr,pole_placement,pid,pd_fuzzy,feedback_linearization,takagi_sugeno \
  --out "$out/roa"

run excite scenarios/excite-paper.toml --out "$out/excite/paper"
run excite scenarios/fig4.toml --duration 20 --tilt-bound 0.05 --signals prbs,moves --out "$out/excite/fig4"

cd "$out"
echo "# results"
find . -type f \( -name '*.csv' -o -name '*.json' -o -name '*.toml' -o -name '*.md' -o -name '*.txt' \) |
  LC_ALL=C sort | xargs sha256sum
echo "# figures"
find . -type f \( -name '*.png' -o -name '*.svg' -o -name '*.gif' \) | LC_ALL=C sort | xargs -r sha256sum
cd /
mv "$out" "$dest"
