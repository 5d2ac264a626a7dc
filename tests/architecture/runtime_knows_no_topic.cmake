# cmake -DSOURCE_DIR=<repo> -P runtime_knows_no_topic.cmake
# Fails when a file under runtime/ names a generated type header ("PubSubTypes"): the runtime is
# a framework that defines no topic; topic tables and generated types belong to the application
# (components/topics). Positive control: the same search must find the topic table.
function(files_naming out dir)
  file(GLOB_RECURSE files LIST_DIRECTORIES false "${dir}/*")
  set(hits "")
  foreach(f IN LISTS files)
    file(STRINGS "${f}" lines REGEX "PubSubTypes")
    if(lines)
      list(APPEND hits "${f}")
    endif()
  endforeach()
  set(${out} "${hits}" PARENT_SCOPE)
endfunction()

files_naming(control "${SOURCE_DIR}/components/topics")
if(NOT control)
  message(FATAL_ERROR "the search found no PubSubTypes in components/topics: the check is broken")
endif()
files_naming(found "${SOURCE_DIR}/runtime")
if(found)
  string(REPLACE ";" "\n  " list "${found}")
  message(FATAL_ERROR "runtime/ must not name generated types (PubSubTypes); found in:\n  ${list}")
endif()
message(STATUS "runtime/ names no generated type")
