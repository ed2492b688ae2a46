canyon_module(eval DEPS canyon::solution)
