# Benchmarks print JSON; they are built with the project and run by hand or by
# tests/bench/run_benchmarks.sh, never by ctest (speed is not a pass/fail unit test).

# The fleet benchmark: N viscous instances at 100 Hz, all states to one subscriber process.
add_executable(sleigh-fleet-bench fleet_bench.cc ../e2e/process.cc)
target_include_directories(sleigh-fleet-bench PRIVATE ../e2e)
target_link_libraries(sleigh-fleet-bench PRIVATE sleigh::client nlohmann_json::nlohmann_json sleigh::warnings)
target_compile_definitions(sleigh-fleet-bench PRIVATE SLEIGH_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
add_dependencies(sleigh-fleet-bench sleighd)
