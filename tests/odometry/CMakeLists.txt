# tests of odometry/ are added as they land
