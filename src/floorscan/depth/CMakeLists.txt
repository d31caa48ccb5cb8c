floorscan_stage(depth DEPS core LIBS ZLIB::ZLIB PkgConfig::PNG PkgConfig::LZ4)
# Kinect v1 capture through libfreenect (Debian libfreenect-dev); without it `capture` says so.
pkg_check_modules(FREENECT IMPORTED_TARGET libfreenect)
if(FREENECT_FOUND)
    target_link_libraries(floorscan_depth PUBLIC PkgConfig::FREENECT)
    target_compile_definitions(floorscan_depth PRIVATE FLOORSCAN_HAVE_FREENECT=1)
endif()
