# The archive explorer's page assets (mixme view), embedded into mixme_view at build time:
# its own HTML/CSS/JS (src/mixme/view/assets/) and Debian's three.js r111 (libjs-three) with
# OrbitControls and the package's copyright file, so the page is one offline file.
set(MIXME_THREE_DIR "/usr/share/javascript/three" CACHE PATH
    "three.js r111 (Debian libjs-three): three.min.js and examples/js/controls/OrbitControls.js")
set(MIXME_THREE_LICENSE "/usr/share/doc/libjs-three/copyright" CACHE FILEPATH
    "three.js licence text inlined into mixme view pages")
foreach(_f ${MIXME_THREE_DIR}/three.min.js ${MIXME_THREE_DIR}/examples/js/controls/OrbitControls.js
           ${MIXME_THREE_LICENSE})
  if(NOT EXISTS ${_f})
    message(FATAL_ERROR "mixme view needs ${_f}: apt-get install libjs-three (scripts/install-deps.sh)")
  endif()
endforeach()
file(GLOB _view_assets CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/mixme/view/assets/*)
set(_view_assets_cc ${PROJECT_BINARY_DIR}/generated/view_assets.cc)
add_custom_command(
  OUTPUT ${_view_assets_cc}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${_view_assets_cc}
          -DASSETS=${PROJECT_SOURCE_DIR}/src/mixme/view/assets
          -DTHREE_JS=${MIXME_THREE_DIR}/three.min.js
          -DORBIT_JS=${MIXME_THREE_DIR}/examples/js/controls/OrbitControls.js
          -DTHREE_LICENSE=${MIXME_THREE_LICENSE}
          -P ${PROJECT_SOURCE_DIR}/cmake/EmbedViewAssets.cmake
  DEPENDS ${_view_assets} ${MIXME_THREE_DIR}/three.min.js
          ${MIXME_THREE_DIR}/examples/js/controls/OrbitControls.js ${MIXME_THREE_LICENSE}
          ${PROJECT_SOURCE_DIR}/cmake/EmbedViewAssets.cmake
  COMMENT "Embedding the mixme view page assets and three.js")
target_sources(mixme_view PRIVATE ${_view_assets_cc})
