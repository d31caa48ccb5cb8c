# The plan's heaviest steps one by one against their PCL counterparts (bench/plan times the whole
# command). PCL is installed for the benchmarks only (scripts/bench.sh); like bench/io, Debian 12's
# VTK config (pulled in by PCL's) names MPI::MPI_C without finding MPI itself.
enable_language(C)
find_package(MPI COMPONENTS C QUIET)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(PCL REQUIRED COMPONENTS common io search kdtree filters features)
floorscan_benchmark(bench_stages SOURCES stages_bench.cpp
                    LIBS floorscan_cloud ${PCL_LIBRARIES} OpenMP::OpenMP_CXX)
target_include_directories(bench_stages SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(bench_stages PRIVATE ${PCL_DEFINITIONS})
