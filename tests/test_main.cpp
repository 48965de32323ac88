// The one Catch2 main of the test executables.
#include "catch_session.h"

int main(int argc, char** argv) { return crowdik::test::RunCatchSession(argc, argv); }
