# Benchmarks measure; they never run as tests.
