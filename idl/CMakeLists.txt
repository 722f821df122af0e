# The wire contract.
#   sleigh::protocol  the owned C++ types of the contract (codes, the types that leave a server,
#                     requests and replies; protocol/include/sleigh/protocol/), header-only, no DDS.
#                     The server core and the client library speak these.
#   sleigh::idl       idlc-generated C types of sleigh.idl, compiled once with the C compiler
#                     (the generated .c is not valid C++, guide §1.3). Only DDS adapter code
#                     (server/dds/, client/lib's session and streams, sleigh::wire) includes it.
#   sleigh::wire      what the DDS adapters of sleighd and of the client library share
#                     (wire/include/sleigh/wire/): one translator per type pair (translate.h,
#                     goal_wire.h), topic names and the one QoS function (topics.h), participant
#                     creation with the built-in loopback-only configuration.
# The recipe for a new topic: README.md in this folder.

add_library(sleigh_protocol INTERFACE)
add_library(sleigh::protocol ALIAS sleigh_protocol)
configure_file(protocol/version.h.in ${CMAKE_CURRENT_BINARY_DIR}/protocol/include/sleigh/protocol/version.h @ONLY)
target_include_directories(sleigh_protocol INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/protocol/include
                                                     ${CMAKE_CURRENT_BINARY_DIR}/protocol/include)
target_link_libraries(sleigh_protocol INTERFACE sleigh::models)

idlc_generate(TARGET sleigh_idl_generated FILES ${CMAKE_CURRENT_SOURCE_DIR}/sleigh.idl)
add_library(sleigh_idl STATIC)
add_library(sleigh::idl ALIAS sleigh_idl)
target_link_libraries(sleigh_idl PRIVATE sleigh_idl_generated PUBLIC CycloneDDS::ddsc)
target_include_directories(sleigh_idl PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
set_target_properties(sleigh_idl PROPERTIES POSITION_INDEPENDENT_CODE ON)

# The loopback XML is compiled into every DDS program (the default when CYCLONEDDS_URI is unset).
set(loopback_xml ${PROJECT_SOURCE_DIR}/server/config/cyclonedds-loopback.xml)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${loopback_xml})
file(READ ${loopback_xml} SLEIGH_LOOPBACK_XML)
configure_file(wire/src/loopback_config.cc.in ${CMAKE_CURRENT_BINARY_DIR}/loopback_config.cc @ONLY)

add_library(sleigh_wire STATIC
  wire/src/topics.cc
  wire/src/participant.cc
  wire/src/security.cc
  wire/src/goal_wire.cc
  wire/src/catalogue_wire.cc
  wire/src/status_wire.cc
  wire/src/request_wire.cc
  wire/src/enums.cc
  ${CMAKE_CURRENT_BINARY_DIR}/loopback_config.cc
)
add_library(sleigh::wire ALIAS sleigh_wire)
target_include_directories(sleigh_wire PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/wire/include)
target_link_libraries(sleigh_wire PUBLIC sleigh::idl sleigh::protocol CycloneDDS::ddsc PRIVATE sleigh::warnings)
set_target_properties(sleigh_wire PROPERTIES POSITION_INDEPENDENT_CODE ON)
