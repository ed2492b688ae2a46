canyon_module(pipeline DEPS canyon::config canyon::estimator canyon::imu canyon::gnss canyon::solution)
