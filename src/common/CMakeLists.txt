canyon_module(common DEPS Eigen3::Eigen fmt::fmt)
