canyon_module(solution DEPS canyon::common)
