// Catch2 main for the smx_convert tests.
#define CATCH_CONFIG_MAIN
#include <catch2/catch.hpp>
