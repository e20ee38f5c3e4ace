// Catch2 main for the smx_lccp tests.
#define CATCH_CONFIG_MAIN
#include <catch2/catch.hpp>
