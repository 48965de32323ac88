// The test characters "as they come" (characters.h).
#include "characters.h"

#include <stdexcept>

namespace characters {

void WriteWildCharacters(const std::string&) {
  throw std::runtime_error("--wild is not written yet");
}

}  // namespace characters
