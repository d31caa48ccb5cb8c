floorscan_stage(rooms DEPS core cloud walls model LIBS opencv::imgproc)
