# Problem modules built on the libraries (seed paper Section IV); nothing in lib/ depends on them.
add_subdirectory(attitude)
add_subdirectory(spacecraft)
add_subdirectory(imu_orientation)
