find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(Threads REQUIRED)
find_package(ZLIB REQUIRED)
canyon_module(sim DEPS canyon::gnss canyon::imu canyon::solution canyon::config canyon::vision ${OpenCV_LIBS} yaml-cpp
  Threads::Threads ZLIB::ZLIB)
target_include_directories(canyon_sim SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
