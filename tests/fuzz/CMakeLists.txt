# libFuzzer targets for every decoder of outside input (README.md in this folder). Built only
# with -DSLEIGH_FUZZ=ON and clang, in a build directory of its own (tests/fuzz/run.sh makes
# build-fuzz/); the whole tree is then compiled with ASan + UBSan and libFuzzer's coverage
# instrumentation (the root CMakeLists.txt adds the flags).

add_library(sleigh_fuzz_cdr STATIC cdr_sample.cc)
target_include_directories(sleigh_fuzz_cdr PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sleigh_fuzz_cdr PUBLIC sleigh::idl CycloneDDS::ddsc)

# sleigh_add_fuzzer(NAME SOURCE LIBS...): fuzz_NAME in build-fuzz/fuzz/.
function(sleigh_add_fuzzer name source)
  add_executable(fuzz_${name} ${source})
  target_link_libraries(fuzz_${name} PRIVATE ${ARGN})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  set_target_properties(fuzz_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
endfunction()

sleigh_add_fuzzer(config_json fuzz_config_json.cc sleigh_server_json)
sleigh_add_fuzzer(goal_grammar fuzz_goal_grammar.cc sleigh::models)
sleigh_add_fuzzer(cli_args fuzz_cli_args.cc sleigh::cli)
sleigh_add_fuzzer(wire fuzz_wire.cc sleigh_server_dds sleigh::wire sleigh_fuzz_cdr)
sleigh_add_fuzzer(plan fuzz_plan.cc sleigh::server_core)

# The wire target's seeds (corpus/wire) are written by this program; run it again after an IDL
# change: build-fuzz/fuzz/make_wire_seeds tests/fuzz/corpus/wire
add_executable(make_wire_seeds make_wire_seeds.cc)
target_link_libraries(make_wire_seeds PRIVATE sleigh::wire sleigh::models sleigh_fuzz_cdr)
set_target_properties(make_wire_seeds PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
