floorscan_stage(walls DEPS core cloud model LIBS OpenMP::OpenMP_CXX opencv::imgproc
                TEST_LIBS floorscan_sim)
