// Catch2 main for the smx_perception tests.
#define CATCH_CONFIG_MAIN
#include <catch2/catch.hpp>
