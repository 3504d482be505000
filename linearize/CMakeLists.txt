heliwake_add_module(linearize PUBLIC heliwake_trim Eigen3::Eigen)
