# cmake -DBUILD_DIR=<mixme build> -DSOURCE_DIR=<this folder> [-DPYTHON=python3
#       -DPYTHON_DIR=<package install dir>] -P consumer_test.cmake
# Installs the build into a fresh temporary prefix, builds tests/package/consumer against it
# with find_package(mixme) and runs it, then imports the installed Python package. Everything is written below the temporary folder.
execute_process(COMMAND mktemp -d /tmp/mixme-package-XXXXXX OUTPUT_VARIABLE tmp
                OUTPUT_STRIP_TRAILING_WHITESPACE COMMAND_ERROR_IS_FATAL ANY)
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  message("${out}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${err}")
  endif()
endfunction()
run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${tmp}/prefix)
foreach(f lib/cmake/mixme/mixmeConfig.cmake lib/cmake/mixme/mixmeTargets.cmake
          include/mixme/core/task.h lib/libmixme_core.a share/mixme/models)
  if(NOT EXISTS ${tmp}/prefix/${f})
    message(FATAL_ERROR "not installed: ${f}")
  endif()
endforeach()
run(${CMAKE_COMMAND} -S ${SOURCE_DIR}/consumer -B ${tmp}/build -DCMAKE_BUILD_TYPE=Release
    -DCMAKE_PREFIX_PATH=${tmp}/prefix)
run(${CMAKE_COMMAND} --build ${tmp}/build -j2)
run(${tmp}/build/mixme_consumer)
# The installed Python package finds its extension and the installed models by itself.
if(PYTHON AND PYTHON_DIR)
  run(${CMAKE_COMMAND} -E env --unset=MIXME_MODELS PYTHONPATH=${tmp}/prefix/${PYTHON_DIR}
      PYTHONDONTWRITEBYTECODE=1 ${PYTHON} ${SOURCE_DIR}/import_installed.py ${tmp}/prefix)
endif()
file(REMOVE_RECURSE ${tmp})
message("package test ok")
