// The Catch2 main of the test executables that drive the Vulkan kernels. Given
// --skip-without-vulkan as its first argument, it first looks for a Vulkan device and, on a
// machine without one, says so and exits with 77, which ctest reports as skipped
// (SKIP_RETURN_CODE, tests/CMakeLists.txt) rather than failed.
#include "catch_session.h"

#include <crowdik/vk.h>

#include <cstdio>
#include <cstring>
#include <memory>

int main(int argc, char** argv) {
  if (argc > 1 && std::strcmp(argv[1], "--skip-without-vulkan") == 0) {
    std::unique_ptr<crowdik::vk::Context> context;
    const crowdik::Error error = crowdik::vk::Context::Create({}, context);
    if (error.code == crowdik::ErrorCode::kNoDevice) {
      std::printf("skipped: %s\n", error.message.c_str());
      return 77;
    }
    argv[1] = argv[0];
    return crowdik::test::RunCatchSession(argc - 1, argv + 1);
  }
  return crowdik::test::RunCatchSession(argc, argv);
}
