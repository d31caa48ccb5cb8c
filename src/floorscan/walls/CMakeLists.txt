floorscan_stage(walls DEPS core cloud model LIBS opencv::imgproc)
