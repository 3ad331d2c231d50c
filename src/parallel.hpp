// When a loop of the step runs on several OpenMP threads.
#pragma once

#include <cstddef>

namespace granwave {

// Loops shorter than this run on one thread: below it, thread start-up and barriers cost more
// than the work (and much more when the machine's other core is busy).
inline constexpr std::ptrdiff_t parallel_threshold = 1024;

} // namespace granwave
