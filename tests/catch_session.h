// The test executables' one call into Catch2 (its implementation compiled once, in
// catch_session.cpp, for every main).
#pragma once

namespace crowdik::test {

// Runs the test cases that the command line selects, as Catch::Session().run does; returns its
// exit code.
int RunCatchSession(int argc, char** argv);

}  // namespace crowdik::test
