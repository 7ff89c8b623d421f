// The matrices of GLU's viewing calls, computed as GLU 9.0.2 (Mesa's libGLU, libutil/project.c)
// computes them, operation for operation, so that a scene's gluPerspective or gluLookAt gives GL
// the very glMultMatrix call a program's would (a recording of the program has that call; a test
// holds the two to the same bits). The project builds without fast-math and with
// -ffp-contract=off: these are the same IEEE operations as the library's compiled code.
#pragma once

#include <array>
#include <optional>

namespace fl::scenes::detail {

// gluPerspective: the column-major double matrix it passes to glMultMatrixd, or nothing where
// GLU returns without a call (zFar == zNear, sin(fovy/2) == 0, aspect == 0).
std::optional<std::array<double, 16>> glu_perspective_matrix(double fovy, double aspect, double z_near, double z_far);

// gluLookAt: the column-major float matrix it passes to glMultMatrixf; it then calls
// glTranslated(-eyex, -eyey, -eyez).
std::array<float, 16> glu_look_at_matrix(double eyex, double eyey, double eyez, double centerx, double centery,
                                         double centerz, double upx, double upy, double upz);

}  // namespace fl::scenes::detail
