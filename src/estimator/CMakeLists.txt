find_package(Ceres 2.1 REQUIRED)
canyon_module(estimator DEPS canyon::gnss canyon::imu Ceres::ceres)
