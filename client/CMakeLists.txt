# Programs for people and the code they share. Each library exports only its own include/ folder,
# so a wrong-way include (a library reaching into a program, the server into the client) fails
# to compile.

# Command-line helpers shared by the programs (no DDS): argument scanning, tables, the model
# catalogue printer.
add_library(sleigh_cli STATIC cli/args.cc cli/table_writer.cc cli/models_command.cc)
add_library(sleigh::cli ALIAS sleigh_cli)
target_include_directories(sleigh_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/cli/include)
target_link_libraries(sleigh_cli PUBLIC sleigh::models PRIVATE nlohmann_json::nlohmann_json sleigh::warnings)

# The protocol types as JSON, field by field (no DDS): the printer of sleighctl and sleigh-web.
add_library(sleigh_json STATIC json/fields_json.cc)
add_library(sleigh::json ALIAS sleigh_json)
target_include_directories(sleigh_json PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/json/include)
target_link_libraries(sleigh_json PUBLIC sleigh::models sleigh::protocol nlohmann_json::nlohmann_json
                      PRIVATE sleigh::warnings)

# sleigh-analyze: offline analysis, no DDS.
add_executable(sleigh-analyze
  analyze/main.cc
  analyze/simulate_command.cc
  analyze/hb_command.cc
  analyze/track_command.cc
  analyze/trajectory.cc
  analyze/export_command.cc
)
target_link_libraries(sleigh-analyze PRIVATE sleigh::cli nlohmann_json::nlohmann_json sleigh::warnings)
# export reads sleigh-record's MCAP files (client/record/): their CDR decoded by Cyclone's
# serializer, without DDS entities.
target_link_libraries(sleigh-analyze PRIVATE sleigh::recording)

# libsleigh_client: the C++ API to sleighd (hides DDS and the generated types).
add_library(sleigh_client STATIC lib/client.cc lib/session.cc lib/routing.cc lib/streams.cc lib/placement.cc)
add_library(sleigh::client ALIAS sleigh_client)
target_include_directories(sleigh_client PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/lib/include)
target_link_libraries(sleigh_client PUBLIC sleigh::models sleigh::protocol Threads::Threads
                      PRIVATE sleigh::wire sleigh::warnings)

# sleighctl: command-line client of sleighd. Its printers are a library of their own, for the
# tests.
add_library(sleigh_ctl_output STATIC ctl/output.cc)
target_include_directories(sleigh_ctl_output PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/ctl/include)
target_link_libraries(sleigh_ctl_output PUBLIC sleigh::client PRIVATE sleigh::json sleigh::warnings)
add_executable(sleighctl ctl/main.cc ctl/fleet_commands.cc ctl/stream_commands.cc)
target_link_libraries(sleighctl PRIVATE sleigh_ctl_output sleigh::client sleigh::cli nlohmann_json::nlohmann_json
                      sleigh::warnings)

# Examples: an external speed + heading controller in its own process.
add_executable(sleigh-speed-controller examples/speed_heading_controller.cc)
target_link_libraries(sleigh-speed-controller PRIVATE sleigh::client sleigh::cli sleigh::warnings)

# sleigh-web: the fleet live in a browser (client/web/README.md).
add_subdirectory(web)
# sleigh-record, sleigh-replay and the MCAP libraries (client/record/README.md).
add_subdirectory(record)
