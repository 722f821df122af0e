# Programs for people and the code they share.

# Command-line helpers shared by sleigh-analyze and sleighctl (no DDS).
add_library(sleigh_cli STATIC cli/args.cc cli/table_writer.cc cli/goal_grammar.cc)
add_library(sleigh::cli ALIAS sleigh_cli)
target_include_directories(sleigh_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sleigh_cli PUBLIC sleigh::models PRIVATE sleigh::warnings)

# sleigh-analyze: offline analysis, no DDS.
add_executable(sleigh-analyze
  analyze/main.cc
  analyze/models_command.cc
  analyze/simulate_command.cc
  analyze/hb_command.cc
  analyze/track_command.cc
  analyze/trajectory.cc
)
target_link_libraries(sleigh-analyze PRIVATE sleigh::cli nlohmann_json::nlohmann_json sleigh::warnings)
