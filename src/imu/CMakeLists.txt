find_package(Ceres 2.1 REQUIRED)
canyon_module(imu DEPS canyon::common Ceres::ceres)
