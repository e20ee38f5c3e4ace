// Catch2 main for the smx_pcd_provider tests.
#define CATCH_CONFIG_MAIN
#include <catch2/catch.hpp>
