floorscan_stage(sim DEPS core io model LIBS OpenMP::OpenMP_CXX)
