chunk_size: 99999999999999999999999999
episodes: -9223372036854775809
base_seed: 0x7fffffffffffffff
max_steps: 1e400
