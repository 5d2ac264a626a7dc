# hyfcq_runtime: the component runtime (DDS). Included from runtime/CMakeLists.txt.
add_library(hyfcq_runtime SHARED
  ${CMAKE_CURRENT_LIST_DIR}/src/topic_registry.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/params.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/logging.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/executor.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/participant.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/pubsub.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/fault.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/node.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/component.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/container.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/launcher.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/child_process.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/raw_type.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/validate.cpp
)
target_include_directories(hyfcq_runtime PUBLIC ${CMAKE_CURRENT_LIST_DIR}/include)
target_link_libraries(hyfcq_runtime PUBLIC fastrtps fastcdr yaml-cpp spdlog::spdlog
  Threads::Threads PRIVATE CLI11::CLI11 ${CMAKE_DL_LIBS})

# hyfcq_add_component(NAME name SOURCES ... [LIBS ...])
#   Builds lib/libhyfcq_component_<name>.so (plugin for `hyfcq run`) and bin/hyfcq-<name>
#   (standalone process) from the same sources. The sources register the component with
#   HYFCQ_REGISTER_COMPONENT(Class, "<name>"). Every component also links the libraries of the
#   global property HYFCQ_COMPONENT_LIBS (the application's topic table, e.g. hyfcq_topics),
#   the standalone executable even when it uses none of their symbols.
set(HYFCQ_STANDALONE_MAIN_IN ${CMAKE_CURRENT_LIST_DIR}/src/standalone_main.cpp.in CACHE INTERNAL "")
function(hyfcq_add_component)
  cmake_parse_arguments(C "" "NAME" "SOURCES;LIBS" ${ARGN})
  set(plugin hyfcq_component_${C_NAME})
  add_library(${plugin} SHARED ${C_SOURCES})
  get_property(app_libs GLOBAL PROPERTY HYFCQ_COMPONENT_LIBS)
  target_link_libraries(${plugin} PUBLIC hyfcq_runtime ${app_libs} ${C_LIBS})
  set(main_cpp ${CMAKE_CURRENT_BINARY_DIR}/hyfcq-${C_NAME}_main.cpp)
  set(HYFCQ_COMPONENT_NAME ${C_NAME})
  configure_file(${HYFCQ_STANDALONE_MAIN_IN} ${main_cpp} @ONLY)
  add_executable(hyfcq-${C_NAME} ${main_cpp})
  target_link_libraries(hyfcq-${C_NAME} PRIVATE -Wl,--no-as-needed ${plugin} ${app_libs} -Wl,--as-needed hyfcq_runtime)
  set_property(GLOBAL APPEND PROPERTY HYFCQ_COMPONENTS ${C_NAME})
endfunction()

add_subdirectory(${CMAKE_CURRENT_LIST_DIR}/cli ${CMAKE_CURRENT_BINARY_DIR}/cli)
if(HYFCQ_BUILD_TESTS)
  add_subdirectory(${CMAKE_CURRENT_LIST_DIR}/test ${CMAKE_CURRENT_BINARY_DIR}/test)
endif()
