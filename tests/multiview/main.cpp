// Catch2 main for the smx_multiview tests.
#define CATCH_CONFIG_MAIN
#include <catch2/catch.hpp>
