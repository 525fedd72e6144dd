# The paper's algorithm and values (Sec. 3.2.4): the defaults, written out for the record.
# Use: wos plan SCENARIO --params paper
sample_reachable: 0
goal_bias: 0
primitive_greedy: 0
primitive_attempts: 1
path_bias: 0
rewire_keeps_subtrees: 0
