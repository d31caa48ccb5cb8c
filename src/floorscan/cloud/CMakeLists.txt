floorscan_stage(cloud DEPS core io LIBS nanoflann::nanoflann OpenMP::OpenMP_CXX opencv::imgproc)
