find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
canyon_module(sim DEPS canyon::gnss canyon::solution ${OpenCV_LIBS} yaml-cpp)
target_include_directories(canyon_sim SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
