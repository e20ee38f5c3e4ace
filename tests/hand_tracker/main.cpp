// Catch2 main for the smx_hand_tracker tests.
#define CATCH_CONFIG_MAIN
#include <catch2/catch.hpp>
