resolution: "0.1"
max_nodes: +500
time_limit_s: 2.5
