# sleigh-record and sleigh-replay: recordings of a sleigh domain in MCAP (README.md here).
#   sleigh_mcap       the MCAP writer and reader, pure (no DDS): include/sleigh/record/mcap_*.h
find_package(zstd REQUIRED CONFIG)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LZ4 REQUIRED IMPORTED_TARGET liblz4)

add_library(sleigh_mcap STATIC mcap_writer.cc mcap_reader.cc crc32.cc compression.cc)
add_library(sleigh::mcap ALIAS sleigh_mcap)
target_include_directories(sleigh_mcap PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sleigh_mcap PRIVATE zstd::libzstd_shared PkgConfig::LZ4 sleigh::warnings)
