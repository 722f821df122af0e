# Recordings (client/record/): the MCAP writer and reader as unit tests.
sleigh_add_test(record_test
  SOURCES mcap_test.cc
  LIBS sleigh::mcap
  LABELS unit)
target_include_directories(record_test PRIVATE ${PROJECT_SOURCE_DIR}/client/record)  # crc32.h, bytes.h
