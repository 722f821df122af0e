# sleigh-web: the fleet live in a browser (README.md here). A client-library program: no DDS
# types, no idlc code. The page's files are embedded at build time (embed_static.cmake).
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET GLOBAL cpp-httplib)  # GLOBAL: tests/bench uses it too
find_package(CLI11 REQUIRED)

set(static_files index.html style.css app.js map.js plots.js controls.js)
set(static_paths ${static_files})
list(TRANSFORM static_paths PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/static/)
string(JOIN "," static_csv ${static_files})  # a ';' would split the command's argument
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/static_files_data.cc
  COMMAND ${CMAKE_COMMAND} -DBASE=${CMAKE_CURRENT_SOURCE_DIR}/static -DFILES=${static_csv}
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/static_files_data.cc -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_static.cmake
  DEPENDS ${static_paths} ${CMAKE_CURRENT_SOURCE_DIR}/embed_static.cmake
  COMMENT "Embedding client/web/static" VERBATIM)

# What the tests reach: the decimator (pure), the JSON and the commands' parsing.
add_library(sleigh_web_core STATIC decimator.cc web_json.cc commands.cc)
target_include_directories(sleigh_web_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sleigh_web_core PUBLIC sleigh::client PRIVATE sleigh::json sleigh::cli sleigh::warnings)

add_executable(sleigh-web main.cc fleet_feed.cc http_server.cc static_files.cc
               ${CMAKE_CURRENT_BINARY_DIR}/static_files_data.cc)
target_include_directories(sleigh-web PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sleigh-web PRIVATE sleigh_web_core PkgConfig::HTTPLIB CLI11::CLI11 nlohmann_json::nlohmann_json
                      sleigh::warnings)
