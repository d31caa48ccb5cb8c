floorscan_stage(render DEPS core model LIBS PkgConfig::CAIRO TEST_LIBS floorscan_sim)

# plan.html inlines three.js and its orbit controls from Debian's libjs-three, and the viewer's
# own page (viewer/), as byte arrays compiled into the library: the binary needs neither
# /usr/share nor the source tree at run time.
set(FLOORSCAN_THREE_DIR /usr/share/javascript/three CACHE PATH "libjs-three, inlined into plan.html")
set(three_js ${FLOORSCAN_THREE_DIR}/three.min.js)
set(orbit_js ${FLOORSCAN_THREE_DIR}/examples/js/controls/OrbitControls.js)
foreach(file IN ITEMS ${three_js} ${orbit_js})
    if(NOT EXISTS ${file})
        message(FATAL_ERROR "${file} not found: install libjs-three (scripts/setup-deps.sh)")
    endif()
endforeach()
set(viewer ${CMAKE_CURRENT_SOURCE_DIR}/viewer)
set(resources_cpp ${CMAKE_CURRENT_BINARY_DIR}/viewer_resources.cpp)
add_custom_command(
    OUTPUT ${resources_cpp}
    COMMAND ${CMAKE_COMMAND} -DOUTPUT=${resources_cpp} -DNAMESPACE=floorscan::render::resources
            "-DENTRIES=kThreeJs=${three_js}|kOrbitControlsJs=${orbit_js}|kViewerHtml=${viewer}/viewer.html|kViewerCss=${viewer}/viewer.css|kViewerJs=${viewer}/viewer.js"
            -P ${PROJECT_SOURCE_DIR}/cmake/EmbedFiles.cmake
    DEPENDS ${three_js} ${orbit_js} ${viewer}/viewer.html ${viewer}/viewer.css ${viewer}/viewer.js
            ${PROJECT_SOURCE_DIR}/cmake/EmbedFiles.cmake
    COMMENT "Embedding three.js and the viewer page into floorscan_render"
    VERBATIM)
target_sources(floorscan_render PRIVATE ${resources_cpp})
