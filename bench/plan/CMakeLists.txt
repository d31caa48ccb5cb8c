# Plan speed: `floorscan plan` against the dissertation's 3D stage rebuilt with PCL (run.sh).
# PCL is installed for the benchmarks only (scripts/bench.sh). Like bench/io, Debian 12's VTK
# config (pulled in by PCL's) names MPI::MPI_C without finding MPI itself.
enable_language(C)
find_package(MPI COMPONENTS C QUIET)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(PCL REQUIRED COMPONENTS common io search kdtree filters features sample_consensus
             segmentation)
# A plain program timed from outside by run.sh, not a Google Benchmark (one run is seconds long and
# its peak RSS is part of the result); named without the bench_ prefix so that scripts/bench.sh
# does not pass it Google Benchmark flags.
add_executable(pcl_dissertation_baseline pcl_dissertation_baseline.cpp)
target_include_directories(pcl_dissertation_baseline SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(pcl_dissertation_baseline PRIVATE ${PCL_DEFINITIONS})
target_link_libraries(pcl_dissertation_baseline PRIVATE ${PCL_LIBRARIES} OpenMP::OpenMP_CXX)
floorscan_warnings(pcl_dissertation_baseline)
set_target_properties(pcl_dissertation_baseline PROPERTIES RUNTIME_OUTPUT_DIRECTORY
                      ${PROJECT_BINARY_DIR}/bench)
# run.sh times the CLI of the same build.
add_dependencies(benchmarks pcl_dissertation_baseline floorscan)
