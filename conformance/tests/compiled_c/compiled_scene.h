// The compiled-C side of the conformance test: every scene file compiled as C (the body of a
// generated function), and the in-process OSMesa run of such a body.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "fixedlight/conformance/reference.h"

namespace fl::compiled_c {

// A generated C function whose body is `#include "scene.scn"`.
using SceneBody = void (*)(void);

struct CompiledScene {
  const char* path;      // absolute path of the scene file
  const char* name;      // path relative to the source tree: "scenes/corpus/x.scn"
  const char* function;  // the generated C function's name
  SceneBody body;
};

// The generated table (scene_table.cpp), one row per scene file found at configure time.
extern const CompiledScene kCompiledScenes[];
extern const std::size_t kCompiledSceneCount;

// One frame end the compiled program reached.
struct FrameEnd {
  std::string by;  // "glutSwapBuffers", "glFlush" or "glFinish"
  conformance::Frame frame;
};

struct CompiledRun {
  bool ok = false;
  std::string message;  // what went wrong when !ok

  // What the body's glutInitWindowSize / glutInitDisplayMode calls asked for (GLUT's defaults
  // otherwise), learned in the throwaway 1x1 run.
  int width = 300, height = 300;
  unsigned display_mode = 0;
  bool window_size_called = false, display_mode_called = false;

  std::string renderer;              // glGetString(GL_RENDERER) of the real context
  std::vector<FrameEnd> frame_ends;  // one per glutSwapBuffers / glFlush / glFinish, in order
  conformance::Frame end_of_body;    // the framebuffer (after glFinish) when the body returned
};

// Runs the body twice in this process: in a throwaway 1x1 OSMesa context to learn the window
// size and display mode, then in a context created exactly as the reference creates it, with a
// capture of the framebuffer at every frame end. GLUT is this executable's shim (glut_shim.cpp).
CompiledRun run_compiled_scene(SceneBody body);

}  // namespace fl::compiled_c
