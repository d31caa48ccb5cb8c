floorscan_stage(rooms DEPS core cloud walls model LIBS OpenMP::OpenMP_CXX opencv::imgproc)
