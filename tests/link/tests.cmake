# Linking beside an engine: crowdik::vk with the system Vulkan loader, crowdik::cpu alone.
