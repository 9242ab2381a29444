# Control math: Eigen only.
ddmr_add_library(ddmr_kinematics kinematics Eigen3::Eigen)
ddmr_add_library(ddmr_trajectory trajectory ddmr_kinematics Eigen3::Eigen)
ddmr_add_library(ddmr_control control ddmr_kinematics ddmr_trajectory)
ddmr_add_library(ddmr_plant plant ddmr_kinematics)
ddmr_add_library(ddmr_estimation estimation ddmr_kinematics)
ddmr_add_library(ddmr_loop loop ddmr_control ddmr_estimation ddmr_trajectory)
ddmr_add_library(ddmr_sim sim ddmr_loop ddmr_plant)
# Edge: the YAML schema.
ddmr_add_library(ddmr_config config ddmr_sim yaml-cpp)
# The wire protocol, shared with the firmware (C-compatible C++11, no dependencies).
ddmr_add_library(ddmr_protocol protocol)
# Edge: the hardware abstraction layer (the simulated backend runs the realistic plant).
ddmr_add_library(ddmr_hal hal ddmr_kinematics ddmr_plant ddmr_rt ddmr_protocol)
# The real-time app's threads: wires rt, the HAL and the control loop.
ddmr_add_library(ddmr_runtime runtime ddmr_hal ddmr_loop ddmr_sim ddmr_rt)
