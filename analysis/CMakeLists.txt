heliwake_add_module(analysis PUBLIC heliwake_linearize Eigen3::Eigen nlohmann_json::nlohmann_json PRIVATE SUNDIALS::cvode)
