# sleighd. Each library exports only its own include/sleigh/server/ folder.
#   sleigh::server_core  fleet, instances, scheduler, command handling (no DDS types; talks to
#                        the world through sleigh/server/transport.h)
#   sleigh_server_dds    the DDS adapter (server/dds/): the only server code that includes
#                        generated headers
#   sleigh_server_json   the configuration file and the checkpoint's JSON form (server/json/):
#                        the only JSON of the server
#   sleigh_server_state  crash recovery's state directory and checkpoint writer (server/state/)
#   sleighd              main.cc wires config, core, adapter, signals and logging
add_library(sleigh_server_core STATIC
  core/config.cc
  core/instance.cc
  core/planner.cc
  core/fleet.cc
  core/world.cc
  core/world_checkpoint.cc
  core/world_plans.cc
  core/request_keys.cc
  core/instance_record.cc
  core/barrier.cc
  core/foreign_ids.cc
  core/plan_queue.cc
  core/scheduler.cc
  core/server_loop.cc
)
add_library(sleigh::server_core ALIAS sleigh_server_core)
target_include_directories(sleigh_server_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/core/include)
target_link_libraries(sleigh_server_core PUBLIC sleigh::models sleigh::protocol Threads::Threads
                      PRIVATE sleigh::warnings)

# The DDS adapter: requests and commands into the core, the Transport on DDS, the input thread.
add_library(sleigh_server_dds STATIC dds/translate.cc dds/dds_transport.cc dds/dds_inputs.cc dds/torque_writers.cc
                                     dds/name_check.cc)
target_include_directories(sleigh_server_dds PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/dds/include)
target_link_libraries(sleigh_server_dds PUBLIC sleigh::server_core sleigh::wire
                      PRIVATE spdlog::spdlog sleigh::warnings)

# The JSON adapter of the configuration.
add_library(sleigh_server_json STATIC json/config_json.cc json/checkpoint_json.cc)
target_include_directories(sleigh_server_json PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/json/include)
target_link_libraries(sleigh_server_json PUBLIC sleigh::server_core PRIVATE nlohmann_json::nlohmann_json sleigh::warnings)

# Crash recovery's files: the state directory and the checkpoint writer thread (server/state/).
add_library(sleigh_server_state STATIC state/state_dir.cc)
target_include_directories(sleigh_server_state PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/state/include)
target_link_libraries(sleigh_server_state PUBLIC sleigh::server_core PRIVATE sleigh_server_json sleigh::warnings)

add_executable(sleighd main.cc)
target_link_libraries(sleighd PRIVATE sleigh_server_dds sleigh_server_json sleigh_server_state spdlog::spdlog
                      sleigh::warnings)
