floorscan_stage(plan DEPS core io cloud walls rooms model render export
                LIBS PkgConfig::PNG opencv::imgproc OpenMP::OpenMP_CXX TEST_LIBS floorscan_sim)
