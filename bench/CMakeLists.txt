# Benchmarks are added below.
