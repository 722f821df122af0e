# sleighd.
#   sleigh::server_core  fleet, instances, scheduler, command handling (no DDS types; talks to
#                        the world through server/core/transport.h)
#   server/dds/          the DDS adapter: the only server files that include generated headers
#   sleighd              main.cc wires config, core, adapter, signals and logging
add_library(sleigh_server_core STATIC
  core/config.cc
  core/instance.cc
  core/planner.cc
  core/fleet.cc
  core/world.cc
  core/barrier.cc
  core/scheduler.cc
  core/server_loop.cc
)
add_library(sleigh::server_core ALIAS sleigh_server_core)
target_include_directories(sleigh_server_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sleigh_server_core PUBLIC sleigh::models sleigh::protocol Threads::Threads
                      PRIVATE sleigh::warnings)

# The DDS adapter: translation IDL <-> core, the Transport on DDS, the input thread.
add_library(sleigh_server_dds STATIC dds/translate.cc dds/dds_transport.cc dds/dds_inputs.cc)
target_include_directories(sleigh_server_dds PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sleigh_server_dds PUBLIC sleigh::server_core sleigh::wire sleigh::idl
                      PRIVATE spdlog::spdlog sleigh::warnings)
target_compile_definitions(sleigh_server_dds PRIVATE SLEIGH_VERSION="${PROJECT_VERSION}")

# The JSON adapter (uses the goal grammar of sleighctl).
add_library(sleigh_server_config STATIC config_json.cc)
target_link_libraries(sleigh_server_config PUBLIC sleigh::server_core PRIVATE sleigh::cli
                      nlohmann_json::nlohmann_json sleigh::warnings)

add_executable(sleighd main.cc)
target_link_libraries(sleighd PRIVATE sleigh_server_dds sleigh_server_config spdlog::spdlog sleigh::warnings)
