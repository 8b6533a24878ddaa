# cmake -DIDL_ROOT=... -DIDL_FILE=pkg/msg/T.idl -DOUT_DIR=... -DFASTDDSGEN=... -P run_fastddsgen.cmake
# fastddsgen also regenerates every included file next to the output; run it in a scratch
# directory and keep only this file's own four outputs, so each type is compiled exactly once.
# Its preprocessor writes TEMP/<Included>.idl.cc for the file and every include, with TEMP
# /tmp by default: two runs that include the same file (in a parallel build) overwrote each
# other's and one failed with "mismatched input '<EOF>'". The scratch directory is the temp.
get_filename_component(rel_dir ${IDL_FILE} DIRECTORY)
get_filename_component(stem ${IDL_FILE} NAME_WE)
string(MAKE_C_IDENTIFIER ${IDL_FILE} scratch_name)
set(scratch ${OUT_DIR}/.scratch/${scratch_name})
file(REMOVE_RECURSE ${scratch})
file(MAKE_DIRECTORY ${scratch} ${OUT_DIR}/${rel_dir})
execute_process(
  COMMAND ${FASTDDSGEN} -replace -t ${scratch} -I ${IDL_ROOT} -d ${scratch} ${IDL_ROOT}/${IDL_FILE}
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT EXISTS ${scratch}/${stem}.h)
  message(FATAL_ERROR "fastddsgen failed on ${IDL_FILE}:\n${out}${err}")
endif()
foreach(suffix .h .cxx PubSubTypes.h PubSubTypes.cxx)
  file(COPY_FILE ${scratch}/${stem}${suffix} ${OUT_DIR}/${rel_dir}/${stem}${suffix} ONLY_IF_DIFFERENT)
endforeach()
file(REMOVE_RECURSE ${scratch})
