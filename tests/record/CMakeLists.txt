# Recordings (client/record/): the MCAP writer and reader and the CDR decoding as unit tests; the
# programs' command lines and their failures at once (an unwritable path, a full disk).
sleigh_add_test(record_test
  SOURCES mcap_test.cc cdr_test.cc
  LIBS sleigh::mcap sleigh::recording sleigh::wire
  LABELS unit)
target_include_directories(record_test PRIVATE ${PROJECT_SOURCE_DIR}/client/record)  # crc32.h, bytes.h

add_test(NAME record.cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/record_cli_test.sh $<TARGET_FILE:sleigh-record>
         $<TARGET_FILE:sleigh-replay> $<TARGET_FILE:sleigh-analyze>)
set_tests_properties(record.cli PROPERTIES LABELS "record;cli" TIMEOUT 60)
