# The naming rule of the README's Architecture section, checked on the source tree:
# for a component folder components/X
#   - its library's public headers are include/hyfcq/X/*.hpp and each declares namespace hyfcq::X,
#   - the hyfcq_* libraries its CMakeLists.txt adds are named hyfcq_X,
#   - its component glue (component/*.cpp, and the top-level sources of a folder without a
#     library, e.g. diagnostics, cli) declares namespace hyfcq::X,
#   - the glue sources are named component/<name>_component.cpp (bus tests: component/test/).
# The shared layer components/common/S (S = map, metrics, px4, ...) follows the same rule with
# S for X. Exceptions, both the root of the shared layer: components/common/include
# (hyfcq/common, namespace hyfcq, hyfcq_common) and components/common/dds (hyfcq/common,
# namespace hyfcq, hyfcq_msg_conversions: the DDS half of hyfcq/common).
# Run: cmake -DSOURCE_DIR=<repo> -P tests/architecture/check_names.cmake (CTest: names_check).
cmake_minimum_required(VERSION 3.22)
if(NOT SOURCE_DIR)
  message(FATAL_ERROR "usage: cmake -DSOURCE_DIR=<repository> -P check_names.cmake")
endif()
set(components_dir "${SOURCE_DIR}/components")
if(NOT IS_DIRECTORY "${components_dir}/common" OR NOT IS_DIRECTORY "${components_dir}/mapper")
  message(FATAL_ERROR "check_names: ${components_dir} does not look like hyfcq's components")
endif()
set(violations 0)
set(checked 0)
macro(violation text)
  message(SEND_ERROR "check_names: ${text}")
  math(EXPR violations "${violations} + 1")
endmacro()

# The hyfcq namespaces a file declares (namespace hyfcq::a::b { -> "hyfcq::a::b").
function(declared_namespaces file out_var)
  file(STRINGS "${file}" lines REGEX "^[ \t]*namespace[ \t]+hyfcq(::[A-Za-z0-9_]+)*[ \t]*\\{")
  set(names "")
  foreach(line ${lines})
    string(REGEX MATCH "hyfcq(::[A-Za-z0-9_]+)*" name "${line}")
    list(APPEND names "${name}")
  endforeach()
  set(${out_var} "${names}" PARENT_SCOPE)
endfunction()

# True if one of `names` is hyfcq::<x> or inside it.
function(has_namespace names x out_var)
  set(found FALSE)
  foreach(name ${names})
    if(name STREQUAL "hyfcq::${x}" OR name MATCHES "^hyfcq::${x}::")
      set(found TRUE)
    endif()
  endforeach()
  set(${out_var} ${found} PARENT_SCOPE)
endfunction()

# A library folder `dir` named `x`: headers, namespaces, targets.
function(check_library dir x)
  set(v 0)
  set(n 0)
  file(RELATIVE_PATH rdir "${SOURCE_DIR}" "${dir}")
  if(IS_DIRECTORY "${dir}/include")
    file(GLOB_RECURSE headers RELATIVE "${dir}/include" "${dir}/include/*")
    foreach(header ${headers})
      math(EXPR n "${n} + 1")
      if(NOT header MATCHES "^hyfcq/${x}/")
        message(SEND_ERROR "check_names: ${rdir}/include/${header} is not under include/hyfcq/${x}/")
        math(EXPR v "${v} + 1")
      elseif(header MATCHES "\\.(hpp|h)$")
        declared_namespaces("${dir}/include/${header}" names)
        has_namespace("${names}" "${x}" ok)
        if(NOT ok)
          message(SEND_ERROR "check_names: ${rdir}/include/${header} declares no namespace hyfcq::${x}")
          math(EXPR v "${v} + 1")
        endif()
      endif()
    endforeach()
  endif()
  if(EXISTS "${dir}/CMakeLists.txt")
    file(STRINGS "${dir}/CMakeLists.txt" libs REGEX "^[ \t]*(hyfcq_)?add_library\\(")
    foreach(line ${libs})
      string(REGEX REPLACE "^[ \t]*(hyfcq_)?add_library\\([ \t]*(NAME[ \t]+)?([A-Za-z0-9_-]+).*"
             "\\3" target "${line}")
      math(EXPR n "${n} + 1")
      # Test-only helper libraries (not hyfcq_*, e.g. generated test types) are not the library.
      if(target MATCHES "^hyfcq_" AND NOT target STREQUAL "hyfcq_${x}")
        message(SEND_ERROR "check_names: ${rdir}/CMakeLists.txt adds library ${target}, not hyfcq_${x}")
        math(EXPR v "${v} + 1")
      endif()
    endforeach()
  endif()
  math(EXPR v "${violations} + ${v}")
  math(EXPR n "${checked} + ${n}")
  set(violations ${v} PARENT_SCOPE)
  set(checked ${n} PARENT_SCOPE)
endfunction()

# The library folders: components/X (X != common) and components/common/S with its own include/
# (S != dds, one of the two exceptions below).
set(libraries "")
file(GLOB entries RELATIVE "${components_dir}" "${components_dir}/*" "${components_dir}/common/*")
foreach(entry ${entries})
  if(IS_DIRECTORY "${components_dir}/${entry}" AND NOT entry MATCHES "^common(/dds)?$"
     AND (NOT entry MATCHES "^common/" OR IS_DIRECTORY "${components_dir}/${entry}/include"))
    list(APPEND libraries "${entry}")
  endif()
endforeach()
foreach(entry ${libraries})
  set(dir "${components_dir}/${entry}")
  get_filename_component(x "${entry}" NAME)
  check_library("${dir}" "${x}")
  if(entry MATCHES "^common/")
    continue()  # the shared layer has no component glue
  endif()
  # Glue: component/*.cpp (named *_component.cpp) and, in a folder without component/, the
  # sources at its top level.
  file(GLOB glue "${dir}/component/*.cpp" "${dir}/component/*.hpp")
  if(NOT IS_DIRECTORY "${dir}/component")
    file(GLOB glue "${dir}/*.cpp" "${dir}/*.hpp")
  endif()
  foreach(source ${glue})
    math(EXPR checked "${checked} + 1")
    get_filename_component(name "${source}" NAME)
    file(RELATIVE_PATH rel "${SOURCE_DIR}" "${source}")
    if(IS_DIRECTORY "${dir}/component" AND name MATCHES "\\.cpp$"
       AND NOT name MATCHES "_component\\.cpp$")
      violation("${rel}: glue sources are named <name>_component.cpp (bus tests go to component/test/)")
    endif()
    declared_namespaces("${source}" names)
    if(names)
      has_namespace("${names}" "${x}" ok)
      if(NOT ok)
        violation("${rel} declares ${names}, not namespace hyfcq::${x}")
      endif()
    endif()
  endforeach()
endforeach()

# The two exceptions: the root of the shared layer keeps hyfcq/common and namespace hyfcq.
foreach(dir "common/include" "common/dds/include")
  file(GLOB_RECURSE headers RELATIVE "${components_dir}/${dir}" "${components_dir}/${dir}/*")
  foreach(header ${headers})
    math(EXPR checked "${checked} + 1")
    if(NOT header MATCHES "^hyfcq/common/")
      violation("components/${dir}/${header} is not under include/hyfcq/common/")
    endif()
  endforeach()
endforeach()

if(violations GREATER 0)
  message(FATAL_ERROR "check_names: ${violations} name(s) break the rule folder = include path = "
                      "namespace = target (README, Architecture)")
endif()
message(STATUS "check_names: ${checked} headers, targets and glue sources follow folder = include "
               "path = namespace = target")
