# LAZ decoding on the real LAZ files of ../shared/data, on one and two threads (no PCL needed).
floorscan_benchmark(bench_io_laz SOURCES laz_bench.cpp LIBS floorscan_io)
target_compile_definitions(bench_io_laz PRIVATE FLOORSCAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Mesh readers, own against Assimp (no PCL needed).
floorscan_benchmark(bench_io_meshes SOURCES meshes_bench.cpp LIBS floorscan_io)

# Scan readers against PCL. PCL is installed for this benchmark only (scripts/bench.sh).
# Debian 12's VTK config (pulled in by PCL's) names MPI::MPI_C without finding MPI itself.
enable_language(C)
find_package(MPI COMPONENTS C QUIET)
find_package(PCL REQUIRED COMPONENTS common io)
floorscan_benchmark(bench_io_readers SOURCES readers_bench.cpp LIBS floorscan_io ${PCL_LIBRARIES})
target_include_directories(bench_io_readers SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(bench_io_readers PRIVATE ${PCL_DEFINITIONS})
