// Catch2's own code (its session, reporters and matchers), compiled once for the two mains
// (test_main.cpp, vk_test_main.cpp): each compile of it takes half a minute.
#include "catch_session.h"

// The implementation without Catch2's main: the mains are the tests' own.
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>

namespace crowdik::test {

int RunCatchSession(int argc, char** argv) { return Catch::Session().run(argc, argv); }

}  // namespace crowdik::test
