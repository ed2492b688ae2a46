canyon_module(config DEPS canyon::common yaml-cpp)
