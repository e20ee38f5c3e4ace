// Catch2's main, compiled once (smx_catch_main) for every test program of tests/.
#define CATCH_CONFIG_MAIN
#include <catch2/catch.hpp>
