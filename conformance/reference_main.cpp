// fl-reference: replays one scene in OSMesa and writes the result to stdout for the parent
// (conformance/src/reference.cpp). Run by the conformance library, not by users.
#include "fixedlight/conformance/reference.h"

int main(int argc, char** argv) { return fl::conformance::reference_child_main(argc, argv); }
