# The layering rule of the README's Architecture section, checked on the source tree:
# no file under components/X/ includes a header that lives under components/Y/ (Y != X), unless
# Y is in the shared library layer (components/common, components/topics; these include only
# each other) or X is the application layer (components/cli: the hyfcq executable).
# Run: cmake -DSOURCE_DIR=<repo> -P tests/architecture/check_layers.cmake (CTest: layers_check).
cmake_minimum_required(VERSION 3.22)
if(NOT SOURCE_DIR)
  message(FATAL_ERROR "usage: cmake -DSOURCE_DIR=<repository> -P check_layers.cmake")
endif()
set(components_dir "${SOURCE_DIR}/components")
file(GLOB entries RELATIVE "${components_dir}" "${components_dir}/*")
set(components "")
foreach(entry ${entries})
  if(IS_DIRECTORY "${components_dir}/${entry}")
    list(APPEND components "${entry}")
  endif()
endforeach()
set(shared_layer common topics)
set(application_layer cli)
if(NOT "common" IN_LIST components OR NOT "mapper" IN_LIST components)
  message(FATAL_ERROR "check_layers: ${components_dir} does not look like hyfcq's components")
endif()

# Which component provides each public header ("hyfcq/<lib>/<file>").
set(header_owners "")
foreach(component ${components})
  file(GLOB_RECURSE headers RELATIVE "${components_dir}/${component}"
       "${components_dir}/${component}/*.hpp" "${components_dir}/${component}/*.h")
  foreach(header ${headers})
    string(REGEX MATCH "include/(hyfcq/.*)$" matched "${header}")
    if(matched)
      set(owner_of_${CMAKE_MATCH_1} "${component}")
      list(APPEND header_owners "${CMAKE_MATCH_1}")
    endif()
  endforeach()
endforeach()

set(violations 0)
set(checked 0)
foreach(component ${components})
  file(GLOB_RECURSE sources "${components_dir}/${component}/*.cpp" "${components_dir}/${component}/*.hpp"
       "${components_dir}/${component}/*.h")
  foreach(source ${sources})
    math(EXPR checked "${checked} + 1")
    file(STRINGS "${source}" includes REGEX "^[ \t]*#[ \t]*include[ \t]*\"hyfcq/")
    foreach(line ${includes})
      string(REGEX MATCH "\"(hyfcq/[^\"]+)\"" matched "${line}")
      set(header "${CMAKE_MATCH_1}")
      if(DEFINED owner_of_${header})
        set(owner "${owner_of_${header}}")
        set(allowed FALSE)
        if(owner STREQUAL component OR component IN_LIST application_layer)
          set(allowed TRUE)
        elseif(owner IN_LIST shared_layer AND NOT component IN_LIST shared_layer)
          set(allowed TRUE)  # a component (or app) uses the shared layer
        elseif(owner IN_LIST shared_layer AND component IN_LIST shared_layer)
          set(allowed TRUE)  # shared libraries use each other
        endif()
        if(NOT allowed)
          file(RELATIVE_PATH rel "${SOURCE_DIR}" "${source}")
          message(SEND_ERROR "${rel} (component ${component}) includes ${header} of component ${owner}")
          math(EXPR violations "${violations} + 1")
        endif()
      endif()
    endforeach()
  endforeach()
endforeach()
if(violations GREATER 0)
  message(FATAL_ERROR "check_layers: ${violations} include(s) across components; move the shared "
                      "code into the shared library layer (components/common)")
endif()
list(LENGTH components component_count)
message(STATUS "check_layers: ${checked} files in ${component_count} component folders include no "
               "other component's header")
