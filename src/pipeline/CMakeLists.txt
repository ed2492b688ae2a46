canyon_module(pipeline DEPS canyon::config canyon::estimator canyon::gnss canyon::solution)
