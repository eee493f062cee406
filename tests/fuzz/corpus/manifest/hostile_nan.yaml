latency_budget: {per_chunk_ms: .nan, warmup_ms: -.inf}
score: .NaN
