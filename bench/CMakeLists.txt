# Benchmark drivers live here; see bench/README.md.
