# Benchmarks print JSON; they are built with the project and run by hand or by
# tests/bench/run_benchmarks.sh, never by ctest (speed is not a pass/fail unit test).
