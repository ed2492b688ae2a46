find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio video features2d calib3d dnn)
find_package(Threads REQUIRED)
canyon_module(vision DEPS canyon::common canyon::config ${OpenCV_LIBS} yaml-cpp Threads::Threads)
target_include_directories(canyon_vision SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
