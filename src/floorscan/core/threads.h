#pragma once

namespace floorscan {

// Number of worker threads for parallel stages (OpenMP). 0 means all cores.
void set_thread_count(int threads);
int thread_count();

}  // namespace floorscan
