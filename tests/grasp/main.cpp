// Catch2 main for the smx_grasp tests.
#define CATCH_CONFIG_MAIN
#include <catch2/catch.hpp>
