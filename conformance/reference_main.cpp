// fl-reference: replays one scene in OSMesa and writes the result to stdout for the parent
// (conformance/src/reference.cpp). Run by the conformance library, not by users.
#include <sys/prctl.h>
#include <signal.h>
#include <unistd.h>

#include "fixedlight/conformance/reference.h"

int main(int argc, char** argv) {
  // The parent starts this child in a process group of its own (so that a time-out kills the
  // child's children too): a parent that dies (SIGTERM, SIGINT from a terminal, kill -9) takes
  // the child with it instead of leaving it running.
  const pid_t parent = getppid();
  prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (getppid() != parent) return 1;  // the parent died before the line above
  return fl::conformance::reference_child_main(argc, argv);
}
