// Catch2 main for the smx_ros2_bridge tests.
#define CATCH_CONFIG_MAIN
#include <catch2/catch.hpp>
