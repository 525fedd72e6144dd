#!/bin/bash
# A campaign split across hosts with GNU parallel, tested on this host alone (`-S :`), then
# merged (issue 16): `wos bench plan`, `wos bench walk` and `wos bench robustness` in 2 shards
# give the same runs as one unsharded campaign. Usage: campaign_test.sh WOS DATA_DIR WORK_DIR
set -euo pipefail
wos=$1
data=$2
work=$3
rm -rf "$work"
mkdir -p "$work"
cd "$work"
hosts=":"  # a real campaign: -S 2/host1,2/host2 (N jobs per host), wos and data on each

# 1. Planning: 2 scenarios x 2 runs, iteration budgets (deterministic), in 2 shards.
plan_args="--scenarios $data/scenarios/rod.yaml $data/scenarios/spacious.yaml --criteria steps \
  --budgets 60 --iterations 2000 --runs 2"
parallel --will-cite -S "$hosts" --workdir "$work" \
  "$wos bench plan $plan_args --shard {}/2 -o plan_shard{}.jsonl --table plan_shard{}.md > /dev/null" \
  ::: 0 1
"$wos" bench plan --from plan_shard0.jsonl plan_shard1.jsonl --table plan_merged.md
"$wos" bench plan $plan_args -o plan_all.jsonl --table plan_all.md > /dev/null
# The same runs (scenario, seed, cost, tree size) in the shards as in one campaign.
key() { jq -c '[.scenario, .seed, .cost, .tree_size]' "$@" | sort; }
diff <(key plan_shard0.jsonl plan_shard1.jsonl) <(key plan_all.jsonl)
[[ $(cat plan_shard0.jsonl plan_shard1.jsonl | wc -l) -eq 4 ]]
grep -q "rod" plan_merged.md

# 2. Walking: two stored plans, one per shard, merged into the walk table.
mkdir plans
cp "$data/plans/walks/rod_seed1.json" "$data/plans/walks/spacious_seed1.json" plans/
parallel --will-cite -S "$hosts" --workdir "$work" \
  "$wos bench walk --plans plans --shard {}/2 -o walk_shard{}.jsonl --table walk_shard{}.md" \
  ::: 0 1
"$wos" bench walk --from walk_shard1.jsonl walk_shard0.jsonl --table walk_merged.md
[[ $(cat walk_shard0.jsonl walk_shard1.jsonl | wc -l) -eq 2 ]]
# Merged in the campaign's order (Rod before Spacious), whatever order the shards came in.
grep -n "^| Rod \|^| Spacious " walk_merged.md | head -2 | cut -d: -f1 | tr '\n' ' ' |
  awk '{ exit !($1 < $2) }'
grep -q "2 of 2 walks reach the goal" walk_merged.md

# 3. Robustness: the sensing sweep (ground truth, estimated) of the two plans, 4 runs in 2
# shards, each writing its own folder, merged by --tables into one set of tables and plot.
parallel --will-cite -S "$hosts" --workdir "$work" \
  "$wos bench robustness --plans plans --sweep sensing --shard {}/2 --out robust{} > /dev/null" \
  ::: 0 1
"$wos" bench robustness --tables robust1/robustness.jsonl robust0/robustness.jsonl \
  --out robust_merged
# Every run index of the campaign once, two in each shard.
[[ $(jq -s -c '[.[].run_index] | sort' robust0/robustness.jsonl robust1/robustness.jsonl) == \
  "[0,1,2,3]" ]]
[[ $(wc -l < robust0/robustness.jsonl) -eq 2 && $(wc -l < robust1/robustness.jsonl) -eq 2 ]]
grep -q "ground truth" robust_merged/robustness.md
grep -q "estimated" robust_merged/robustness.md
[[ -s robust_merged/impulse.png || ! -e robust_merged/impulse.png ]]
echo "campaign test passed"
