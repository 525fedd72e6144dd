# Planner extensions measured to beat the paper's algorithm (docs/benchmarks.md, docs/planner.md,
# "Recommended parameters"); every other key keeps the paper's value (Sec. 3.2.4).
# Use: wos plan SCENARIO --params recommended   (or --params data/planner/recommended.yaml)
sample_reachable: 1       # p_rand only on cells a foot can reach from the start (ReachableRegion)
primitive_greedy: 0.5     # half the iterations take the primitive closest to p_rand under mu
primitive_attempts: 3     # ... and try up to 3 primitives until one passes R1-R3
path_bias: 0.6            # once a plan exists, 60 % of p_rand about the best plan
path_bias_sigma: 0.2      # [m] standard deviation of those samples per axis
rewire_keeps_subtrees: 1  # a rewire that would break a child's step is skipped (no removal)
foothold_adjust: 1        # a footstep failing R1 with most of its sole on one level is moved onto it (docs/planner.md)
