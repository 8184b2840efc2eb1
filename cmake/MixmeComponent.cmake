# mixme_component(NAME DEPS ... [DEFINES ...] [INCLUDES ...]): static library mixme_NAME from src/mixme/NAME/*.cc.
# Each is recorded in the global property MIXME_COMPONENTS (installed and exported, see
# cmake/MixmePackage.cmake); headers are found as "mixme/NAME/x.h" in the build and install trees.
# A folder with no .cc yet becomes an INTERFACE library, so the build works while a
# component is being written.
function(mixme_component name)
  cmake_parse_arguments(ARG "" "" "DEPS;DEFINES;INCLUDES" ${ARGN})
  file(GLOB _sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/mixme/${name}/*.cc)
  if(_sources)
    add_library(mixme_${name} STATIC ${_sources})
    target_include_directories(mixme_${name} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>
                               $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
    target_link_libraries(mixme_${name} PUBLIC ${ARG_DEPS})
    target_compile_options(mixme_${name} PRIVATE -Wall -Wextra $<$<BOOL:${MIXME_WERROR}>:-Werror>)
    target_compile_definitions(mixme_${name} PRIVATE MIXME_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    target_compile_definitions(mixme_${name} PUBLIC ${ARG_DEFINES})
    set_property(GLOBAL APPEND PROPERTY MIXME_COMPONENTS mixme_${name})
    target_include_directories(mixme_${name} PUBLIC ${ARG_INCLUDES})
  else()
    add_library(mixme_${name} INTERFACE)
    target_include_directories(mixme_${name} INTERFACE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>
                               $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
    target_link_libraries(mixme_${name} INTERFACE ${ARG_DEPS})
    target_compile_definitions(mixme_${name} INTERFACE ${ARG_DEFINES})
    set_property(GLOBAL APPEND PROPERTY MIXME_COMPONENTS mixme_${name})
    target_include_directories(mixme_${name} INTERFACE ${ARG_INCLUDES})
  endif()
endfunction()

# Drops the sources of a component whose file names start with PREFIX (optional features).
function(mixme_exclude_sources name prefix)
  if(TARGET mixme_${name})
    get_target_property(_type mixme_${name} TYPE)
    if(NOT _type STREQUAL "INTERFACE_LIBRARY")
      get_target_property(_srcs mixme_${name} SOURCES)
      list(FILTER _srcs EXCLUDE REGEX "/${prefix}[^/]*$")
      set_target_properties(mixme_${name} PROPERTIES SOURCES "${_srcs}")
    endif()
  endif()
endfunction()
