# Every topic type of the system. C++ types are generated at build time by fastddsgen (never
# committed); saviour-idl-reflect adds the reflection layer and the type registry.
find_program(FASTDDSGEN fastddsgen REQUIRED)

file(GLOB_RECURSE SAVIOUR_IDL_FILES RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/*.idl)
list(SORT SAVIOUR_IDL_FILES)
set(SAVIOUR_IDL_FILES ${SAVIOUR_IDL_FILES} PARENT_SCOPE)

set(gen_dir ${CMAKE_BINARY_DIR}/gen)
set(type_sources)
set(pubsub_sources)
foreach(idl ${SAVIOUR_IDL_FILES})
  string(REGEX REPLACE "\\.idl$" "" stem ${idl})
  set(outputs ${gen_dir}/${stem}.h ${gen_dir}/${stem}.cxx
              ${gen_dir}/${stem}PubSubTypes.h ${gen_dir}/${stem}PubSubTypes.cxx)
  add_custom_command(
    OUTPUT ${outputs}
    COMMAND ${CMAKE_COMMAND} -DIDL_ROOT=${CMAKE_CURRENT_SOURCE_DIR} -DIDL_FILE=${idl}
            -DOUT_DIR=${gen_dir} -DFASTDDSGEN=${FASTDDSGEN}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/run_fastddsgen.cmake
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${idl} ${CMAKE_CURRENT_SOURCE_DIR}/run_fastddsgen.cmake
    COMMENT "fastddsgen ${idl}" VERBATIM)
  list(APPEND type_sources ${gen_dir}/${stem}.cxx)
  list(APPEND pubsub_sources ${gen_dir}/${stem}PubSubTypes.cxx)
endforeach()

set(reflect_header ${gen_dir}/saviour/dds/generated_types.h)
set(reflect_source ${gen_dir}/saviour/dds/generated_registry.cc)
add_custom_command(
  OUTPUT ${reflect_header} ${reflect_source}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${gen_dir}/saviour/dds
  COMMAND saviour-idl-reflect --root ${CMAKE_CURRENT_SOURCE_DIR}
          --header ${reflect_header} --source ${reflect_source} ${SAVIOUR_IDL_FILES}
  DEPENDS saviour-idl-reflect ${SAVIOUR_IDL_FILES}
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
  COMMENT "saviour-idl-reflect: reflection for ${CMAKE_CURRENT_SOURCE_DIR}" VERBATIM)

# The message types themselves: plain C++ classes serialised with Fast CDR.
add_library(saviour_msgs STATIC ${type_sources} ${reflect_header})
target_include_directories(saviour_msgs PUBLIC ${gen_dir})
target_link_libraries(saviour_msgs PUBLIC fastcdr saviour_dds_api)
set_target_properties(saviour_msgs PROPERTIES POSITION_INDEPENDENT_CODE ON)

# The registry of every type (JSON/YAML conversion for the tools), kept apart so components
# that only publish a few types do not link it.
add_library(saviour_msgs_registry STATIC ${reflect_source})
target_link_libraries(saviour_msgs_registry PUBLIC saviour_msgs saviour_dds_reflection)

# fastddsgen's own TopicDataTypes: only the plain-Fast-DDS baseline benchmark uses them.
add_library(saviour_msgs_fastdds_pubsub STATIC ${pubsub_sources})
target_link_libraries(saviour_msgs_fastdds_pubsub PUBLIC saviour_msgs fastrtps)
