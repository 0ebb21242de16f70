# Google Benchmark suites (added below).
