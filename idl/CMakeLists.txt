# The wire contract.
#   sleigh::idl       idlc-generated C types of sleigh.idl, compiled once with the C compiler
#                     (the generated .c is not valid C++, guide §1.3). Only the DDS adapter files
#                     of server/ and client/ include its header.
#   sleigh::wire      what the DDS adapters of sleighd and of the client library share: topic
#                     names, the one QoS function, participant creation with the built-in
#                     loopback-only configuration, control::Goal <-> GoalSpec.
#   sleigh::protocol  header-only codes (errors, modes, events) shared by the server core and the
#                     client library; no DDS.
idlc_generate(TARGET sleigh_idl_generated FILES ${CMAKE_CURRENT_SOURCE_DIR}/sleigh.idl)

add_library(sleigh_idl STATIC)
add_library(sleigh::idl ALIAS sleigh_idl)
target_link_libraries(sleigh_idl PRIVATE sleigh_idl_generated PUBLIC CycloneDDS::ddsc)
target_include_directories(sleigh_idl PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
set_target_properties(sleigh_idl PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_library(sleigh_protocol INTERFACE)
add_library(sleigh::protocol ALIAS sleigh_protocol)
target_include_directories(sleigh_protocol INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)

# The loopback XML is compiled into every DDS program (the default when CYCLONEDDS_URI is unset).
set(loopback_xml ${PROJECT_SOURCE_DIR}/server/config/cyclonedds-loopback.xml)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${loopback_xml})
file(READ ${loopback_xml} SLEIGH_LOOPBACK_XML)
configure_file(wire/loopback_config.cc.in ${CMAKE_CURRENT_BINARY_DIR}/loopback_config.cc @ONLY)

# The part of the DDS adapters that sleighd and the client library share.
add_library(sleigh_wire STATIC wire/topics.cc wire/participant.cc wire/goal_wire.cc
            ${CMAKE_CURRENT_BINARY_DIR}/loopback_config.cc)
add_library(sleigh::wire ALIAS sleigh_wire)
target_include_directories(sleigh_wire PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sleigh_wire PUBLIC sleigh::idl sleigh::models sleigh::protocol CycloneDDS::ddsc PRIVATE sleigh::warnings)
