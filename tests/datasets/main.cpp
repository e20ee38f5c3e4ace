// Catch2 main for the data set tests.
#define CATCH_CONFIG_MAIN
#include <catch2/catch.hpp>
