# Generates C++ for every IDL file with fastddsgen at build time (never committed) and
# exposes them as one library target: hyfcq_msgs.
find_program(FASTDDSGEN fastddsgen REQUIRED)

set(HYFCQ_IDL_FILES
  hyfcq_msgs/common.idl
  hyfcq_msgs/state.idl
  hyfcq_msgs/sensing.idl
  hyfcq_msgs/map.idl
  hyfcq_msgs/planning.idl
  hyfcq_msgs/control.idl
  hyfcq_msgs/hardware.idl
  hyfcq_msgs/mission.idl
  hyfcq_msgs/sim.idl
  hyfcq_msgs/diagnostics.idl
  px4_msgs/px4.idl
  foxglove/foxglove.idl
)
set(HYFCQ_IDL_FILES ${HYFCQ_IDL_FILES} PARENT_SCOPE)

set(gen_root ${CMAKE_CURRENT_BINARY_DIR}/gen)
set(gen_sources)
foreach(idl ${HYFCQ_IDL_FILES})
  get_filename_component(pkg ${idl} DIRECTORY)
  get_filename_component(stem ${idl} NAME_WE)
  set(out_dir ${gen_root}/${pkg})
  set(outs
    ${out_dir}/${stem}.cxx ${out_dir}/${stem}.h
    ${out_dir}/${stem}PubSubTypes.cxx ${out_dir}/${stem}PubSubTypes.h
    ${out_dir}/${stem}TypeObject.cxx ${out_dir}/${stem}TypeObject.h)
  # fastddsgen also regenerates the files of every included IDL, so each IDL is generated in a
  # directory of its own and only its own files are copied out (no two commands write one
  # file). register<stem>Types() is patched to run once (see register_once.cmake). -t keeps the
  # preprocessed IDL in that directory too: by default it is /tmp/<stem>.idl.cc, which two builds
  # running at once overwrite for each other (a structure from the other tree then counts as an
  # included one and <stem>PubSubTypes.* is silently not generated).
  set(tmp_dir ${gen_root}/tmp/${pkg}/${stem})
  add_custom_command(
    OUTPUT ${outs}
    COMMAND ${CMAKE_COMMAND} -E rm -rf ${tmp_dir}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${tmp_dir} ${out_dir}
    COMMAND ${FASTDDSGEN} -typeros2 -typeobject -replace -cs -t ${tmp_dir}
            -I ${CMAKE_CURRENT_SOURCE_DIR}/${pkg} -d ${tmp_dir}
            ${CMAKE_CURRENT_SOURCE_DIR}/${idl} > ${out_dir}/${stem}.log
    COMMAND ${CMAKE_COMMAND} -E copy ${tmp_dir}/${stem}.cxx ${tmp_dir}/${stem}.h
            ${tmp_dir}/${stem}PubSubTypes.cxx ${tmp_dir}/${stem}PubSubTypes.h
            ${tmp_dir}/${stem}TypeObject.h ${out_dir}
    COMMAND ${CMAKE_COMMAND} -DIN=${tmp_dir}/${stem}TypeObject.cxx
            -DOUT=${out_dir}/${stem}TypeObject.cxx -DSTEM=${stem}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/register_once.cmake
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${idl} ${CMAKE_CURRENT_SOURCE_DIR}/register_once.cmake
    COMMENT "fastddsgen ${idl}"
    VERBATIM)
  list(APPEND gen_sources ${out_dir}/${stem}.cxx ${out_dir}/${stem}PubSubTypes.cxx
       ${out_dir}/${stem}TypeObject.cxx)
endforeach()

# Flattened IDL text of every file (for MCAP schemas), embedded at build time.
set(idl_bundle ${gen_root}/idl_bundle.cpp)
string(REPLACE ";" "," idl_files_arg "${HYFCQ_IDL_FILES}")
add_custom_command(
  OUTPUT ${idl_bundle}
  COMMAND ${CMAKE_COMMAND} -DOUT=${idl_bundle} -DIDL_ROOT=${CMAKE_CURRENT_SOURCE_DIR}
          "-DIDL_FILES=${idl_files_arg}" -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_idl.cmake
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/embed_idl.cmake ${HYFCQ_IDL_FILES}
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
  COMMENT "embedding IDL text"
  VERBATIM)

add_library(hyfcq_msgs SHARED ${gen_sources} ${idl_bundle})
target_include_directories(hyfcq_msgs PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${gen_root} ${gen_root}/hyfcq_msgs ${gen_root}/px4_msgs)
target_link_libraries(hyfcq_msgs PUBLIC fastrtps fastcdr)
# Generated code is not ours to keep warning-free.
target_compile_options(hyfcq_msgs PRIVATE -w)
