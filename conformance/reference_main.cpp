// fl-reference: replays one scene in OSMesa and writes the result to stdout for the parent
// (conformance/src/reference.cpp). Run by the conformance library, not by users.
#include <sys/prctl.h>
#include <sys/resource.h>
#include <signal.h>
#include <unistd.h>

#include <cstdint>

#include "fixedlight/conformance/reference.h"
#include "fixedlight/raster/machine.h"

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kAddressSanitizer = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kAddressSanitizer = true;
#else
constexpr bool kAddressSanitizer = false;
#endif
#else
constexpr bool kAddressSanitizer = false;
#endif

int main(int argc, char** argv) {
  // The parent starts this child in a process group of its own (so that a time-out kills the
  // child's children too): a parent that dies (SIGTERM, SIGINT from a terminal, kill -9) takes
  // the child with it instead of leaving it running.
  const pid_t parent = getppid();
  prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (getppid() != parent) return 1;  // the parent died before the line above
  // Mesa's own memory is bounded too: a polygon of 22 million vertices (within the array limits)
  // took 18 GB in the driver. Its heap and anonymous mappings may take half of the memory
  // available at the start; past it Mesa's allocations fail and the child reports out of memory
  // or crashes, and the parent says so, instead of the machine running out.
  // (Not under AddressSanitizer, whose shadow memory is a reservation this limit would refuse.)
  const std::size_t available = fl::raster::available_memory_bytes();
  if (available != SIZE_MAX && !kAddressSanitizer) {
    struct rlimit limit {};
    if (getrlimit(RLIMIT_DATA, &limit) == 0) {
      const rlim_t half = static_cast<rlim_t>(available / 2);
      if (limit.rlim_max == RLIM_INFINITY || half < limit.rlim_max) {
        limit.rlim_cur = half;
        setrlimit(RLIMIT_DATA, &limit);
      }
    }
  }
  return fl::conformance::reference_child_main(argc, argv);
}
