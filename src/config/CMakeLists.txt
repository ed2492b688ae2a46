canyon_module(config DEPS canyon::gnss yaml-cpp)
