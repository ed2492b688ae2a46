canyon_module(gnss DEPS canyon::common)
