// Catch2 main for the smx_mcap tests.
#define CATCH_CONFIG_MAIN
#include <catch2/catch.hpp>
