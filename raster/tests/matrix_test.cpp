// Degenerate matrix calls as Mesa's matrix library meets them (matrix.c, m_matrix.c), and the
// spec's short-axis rotation against known reference defect rotation-short-axis-ignored.
#include <catch2/catch.hpp>

#include <cmath>

#include "fixedlight/lighting/derive.h"
#include "fixedlight/raster/machine.h"
#include "fixedlight/raster/matrix.h"

using fl::Arithmetic;
using fl::raster::MesaMatrix;

TEST_CASE("a zero-angle rotation changes neither the matrix nor its flags", "[raster][matrix]") {
  for (float angle : {0.0f, -0.0f}) {
    MesaMatrix m;
    m.rotate(angle, 0.0f, 0.0f, 1.0f);
    CHECK(m.flags() == 0);
    m.scale(1.3f, 1.3f, 1.3f);
    m.analyse();
    // A scale alone: the no-rotation inverse, 1 / 1.3 exactly, not 1.3 / 1.69.
    CHECK(m.type() == MesaMatrix::Type::ThreeDNoRot);
    CHECK(m.inverse().at(0, 0) == 1.0f / 1.3f);
    CHECK(m.inverse().at(2, 2) == 1.0f / 1.3f);
  }
  // Any other angle about the same axis is a rotation, even where its sine rounds to zero.
  MesaMatrix r;
  r.rotate(360.0f, 0.0f, 0.0f, 1.0f);
  CHECK((r.flags() & MesaMatrix::kRotation) != 0);
}

TEST_CASE("glRotate about an axis shorter than 1e-4 rotates, unless the variation asks for Mesa's skip",
          "[raster][matrix]") {
  fl::raster::Machine<Arithmetic::Float> spec_like(8, 8);
  REQUIRE(spec_like.rotate(90.0, 1e-5, 1e-5, 0.0) == fl::GLError::NoError);
  // About (1, 1, 0) / sqrt(2) by 90 degrees: x goes to (1/2, 1/2, -1/sqrt(2)).
  const auto& m = spec_like.modelview().m();
  CHECK(m.at(0, 0) == Approx(0.5f).margin(1e-6));
  CHECK(m.at(1, 0) == Approx(0.5f).margin(1e-6));
  CHECK(m.at(2, 0) == Approx(-std::sqrt(0.5f)).margin(1e-6));

  fl::raster::Machine<Arithmetic::Float> mesa(8, 8);
  mesa.set_variations(fl::lighting::kMesaRotationShortAxisIgnored);
  REQUIRE(mesa.rotate(90.0, 1e-5, 1e-5, 0.0) == fl::GLError::NoError);
  CHECK(mesa.modelview().m() == fl::Mat4f::identity());
  // A coordinate axis of any length takes Mesa's optimised path, variation or not.
  REQUIRE(mesa.rotate(90.0, 0.0, 0.0, 1e-6) == fl::GLError::NoError);
  CHECK(mesa.modelview().m().at(1, 0) == Approx(1.0f));

  fl::raster::Machine<Arithmetic::Spec> exact(8, 8);
  REQUIRE(exact.rotate(90.0, 1e-5, 1e-5, 0.0) == fl::GLError::NoError);
  CHECK(exact.modelview().m().at(2, 0) == Approx(-std::sqrt(0.5)).margin(1e-12));
}
