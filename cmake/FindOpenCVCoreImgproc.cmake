# Debian's libopencv-core-dev and libopencv-imgproc-dev ship headers and libraries but no
# OpenCVConfig.cmake (that comes with the full libopencv-dev), so locate the two modules here.
find_path(OpenCVCoreImgproc_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4)
find_library(OpenCVCoreImgproc_CORE_LIBRARY opencv_core)
find_library(OpenCVCoreImgproc_IMGPROC_LIBRARY opencv_imgproc)
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(OpenCVCoreImgproc REQUIRED_VARS OpenCVCoreImgproc_INCLUDE_DIR
                                  OpenCVCoreImgproc_CORE_LIBRARY OpenCVCoreImgproc_IMGPROC_LIBRARY)
if(OpenCVCoreImgproc_FOUND AND NOT TARGET opencv::core)
    add_library(opencv::core UNKNOWN IMPORTED)
    set_target_properties(opencv::core PROPERTIES IMPORTED_LOCATION
                          ${OpenCVCoreImgproc_CORE_LIBRARY} INTERFACE_INCLUDE_DIRECTORIES
                          ${OpenCVCoreImgproc_INCLUDE_DIR})
    add_library(opencv::imgproc UNKNOWN IMPORTED)
    set_target_properties(opencv::imgproc PROPERTIES IMPORTED_LOCATION
                          ${OpenCVCoreImgproc_IMGPROC_LIBRARY} INTERFACE_LINK_LIBRARIES opencv::core)
endif()
