# sleighd.
#   sleigh::server_core  fleet, instances, scheduler, command handling (no DDS types; talks to
#                        the world through server/core/transport.h)
#   server/dds/          the DDS adapter: the only server files that include generated headers
#   sleighd              main.cc wires config, core, adapter, signals and logging
add_library(sleigh_server_core STATIC
  core/config.cc
  core/instance.cc
  core/fleet.cc
  core/world.cc
  core/scheduler.cc
  core/server_loop.cc
)
add_library(sleigh::server_core ALIAS sleigh_server_core)
target_include_directories(sleigh_server_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sleigh_server_core PUBLIC sleigh::models sleigh::protocol Threads::Threads
                      PRIVATE sleigh::warnings)
