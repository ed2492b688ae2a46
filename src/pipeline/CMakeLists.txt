canyon_module(pipeline DEPS canyon::config canyon::gnss canyon::solution)
