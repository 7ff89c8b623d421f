// Tessellation of GLUT's shapes, reproducing freeglut 3.4.0 (fg_geometry.c, fg_teapot.c)
// value for value. Each expression below is written so that it performs the same
// single-precision operations, with the same operands in the same order, as freeglut does;
// the project builds with -ffp-contract=off and without fast-math, so these are exact IEEE
// operations just like in Debian's libglut. Do not "simplify" the arithmetic.
#include "fixedlight/scenes/glut_shapes.h"
#include "fixedlight/scenes/scene.h"

#include <math.h>  // ::sincos (GNU), the very libm entry point freeglut's compiled code calls

#include <array>
#include <span>
#include <cmath>
#include <cstdlib>
#include <numbers>
#include <utility>

namespace fl::scenes {
namespace {

using glenum::kLineLoop;
using glenum::kLines;
using glenum::kLineStrip;
using glenum::kTriangles;
using glenum::kTriangleStrip;
using glenum::kUnsignedShort;

// freeglut stores every index as GLushort, silently wrapping past 65535.
uint32_t ushort_index(long v) { return static_cast<uint16_t>(static_cast<unsigned long>(v)); }

ShapeDraw elements(uint32_t mode, std::vector<uint32_t> indices) {
  ShapeDraw d;
  d.mode = mode;
  d.count = static_cast<uint32_t>(indices.size());
  d.indices = std::move(indices);
  d.index_type = kUnsignedShort;
  return d;
}

ShapeDraw arrays(uint32_t mode, uint32_t first, uint32_t count) {
  ShapeDraw d;
  d.mode = mode;
  d.first = first;
  d.count = count;
  return d;
}

void push3(std::vector<float>& v, float x, float y, float z) {
  v.push_back(x);
  v.push_back(y);
  v.push_back(z);
}

// Sine/cosine samples around a circle, n+1 entries with the last equal to the first (or, for a
// half circle, sin = 0 and cos = -1 at the end). A negative n walks the circle clockwise.
// The step angle is a float; each sample is sin/cos of (step * i) evaluated in double and
// rounded to float. Entry 0 is exactly (0, 1).
struct CircleTable {
  std::vector<float> sin, cos;
};

CircleTable circle_table(int n, bool half_circle) {
  const int size = std::abs(n);
  const float pi = static_cast<float>(std::numbers::pi);
  const float step = static_cast<float>(half_circle ? 1 : 2) * pi / static_cast<float>(n == 0 ? 1 : n);
  CircleTable t;
  t.sin.resize(static_cast<std::size_t>(size) + 1);
  t.cos.resize(static_cast<std::size_t>(size) + 1);
  t.sin[0] = 0.0f;
  t.cos[0] = 1.0f;
  for (int i = 1; i < size; ++i) {
    double s = 0.0, c = 0.0;
    ::sincos(static_cast<double>(step * static_cast<float>(i)), &s, &c);
    t.sin[i] = static_cast<float>(s);
    t.cos[i] = static_cast<float>(c);
  }
  if (half_circle) {
    t.sin[size] = 0.0f;
    t.cos[size] = -1.0f;
  } else {
    t.sin[size] = t.sin[0];
    t.cos[size] = t.cos[0];
  }
  return t;
}

// ---------------------------------------------------------------------------------------------
// Sphere: vertex 0 is the north pole, then stacks-1 rings of `slices` vertices from north to
// south (each ring clockwise seen from +z, starting on +x), then the south pole. Normals are the
// unit-sphere points; positions are those times the radius.
bool sphere_arrays(float radius, int slices, int stacks, ShapeMesh& m) {
  if (slices <= 0 || stacks < 2) return false;  // slices < 0: freeglut's behaviour is undefined
  const CircleTable around = circle_table(-slices, false);
  const CircleTable down = circle_table(stacks, true);
  const std::size_t n = static_cast<std::size_t>(slices) * static_cast<std::size_t>(stacks - 1) + 2;
  m.positions.reserve(3 * n);
  m.normals.reserve(3 * n);
  push3(m.positions, 0.f, 0.f, radius);
  push3(m.normals, 0.f, 0.f, 1.f);
  for (int i = 1; i < stacks; ++i) {
    for (int j = 0; j < slices; ++j) {
      const float x = around.cos[j] * down.sin[i];
      const float y = around.sin[j] * down.sin[i];
      const float z = down.cos[i];
      push3(m.positions, x * radius, y * radius, z * radius);
      push3(m.normals, x, y, z);
    }
  }
  push3(m.positions, 0.f, 0.f, -radius);
  push3(m.normals, 0.f, 0.f, -1.f);
  return true;
}

// ---------------------------------------------------------------------------------------------
// Cone (base on z = 0, apex towards +height): vertex 0 is the base centre, then one ring of
// `slices` base-cap vertices (normal -z), then stacks+1 side rings from the base up to the apex.
// Side normals are (cos*cosn, sin*cosn, sinn) for every ring including the apex ring, whose
// radius is whatever stacks float subtractions of base/stacks leave (not forced to 0).
bool cone_arrays(float base, float height, int slices, int stacks, ShapeMesh& m) {
  float z = 0;
  float r = base;
  const float z_step = height / static_cast<float>(stacks > 0 ? stacks : 1);
  const float r_step = base / static_cast<float>(stacks > 0 ? stacks : 1);
  // The squares and their sum are float; the root and the quotient are double.
  const float sq = height * height + base * base;
  const float cosn = static_cast<float>(static_cast<double>(height) / std::sqrt(static_cast<double>(sq)));
  const float sinn = static_cast<float>(static_cast<double>(base) / std::sqrt(static_cast<double>(sq)));
  if (slices <= 0 || stacks < 1) return false;  // slices < 0: freeglut's behaviour is undefined

  const CircleTable around = circle_table(-slices, false);
  const std::size_t n = static_cast<std::size_t>(slices) * static_cast<std::size_t>(stacks + 2) + 1;
  m.positions.reserve(3 * n);
  m.normals.reserve(3 * n);
  push3(m.positions, 0.f, 0.f, z);
  push3(m.normals, 0.f, 0.f, -1.f);
  for (int j = 0; j < slices; ++j) {
    push3(m.positions, around.cos[j] * r, around.sin[j] * r, z);
    push3(m.normals, 0.f, 0.f, -1.f);
  }
  for (int i = 0; i < stacks + 1; ++i) {
    for (int j = 0; j < slices; ++j) {
      push3(m.positions, around.cos[j] * r, around.sin[j] * r, z);
      push3(m.normals, around.cos[j] * cosn, around.sin[j] * cosn, sinn);
    }
    z += z_step;
    r -= r_step;
  }
  return true;
}

// ---------------------------------------------------------------------------------------------
// Torus around the z axis: vertex (ring j, side i) at index j*sides + i. Rings go
// counter-clockwise around z starting on +x; sides go clockwise around the tube starting on
// the outer equator.
bool torus_arrays(float inner, float outer, int sides, int rings, ShapeMesh& m) {
  if (sides < 2 || rings < 2) return false;
  const CircleTable ring = circle_table(rings, false);
  const CircleTable side = circle_table(-sides, false);
  const std::size_t n = static_cast<std::size_t>(sides) * static_cast<std::size_t>(rings);
  m.positions.reserve(3 * n);
  m.normals.reserve(3 * n);
  for (int j = 0; j < rings; ++j) {
    for (int i = 0; i < sides; ++i) {
      const float dist = outer + side.cos[i] * inner;
      push3(m.positions, ring.cos[j] * dist, ring.sin[j] * dist, side.sin[i] * inner);
      push3(m.normals, ring.cos[j] * side.cos[i], ring.sin[j] * side.cos[i], side.sin[i]);
    }
  }
  return true;
}

// ---------------------------------------------------------------------------------------------
// Polyhedra (fg_geometry.c's "platonic solids" and the cube): a table of corners, one normal per
// face and each face's corners; freeglut copies corner and face normal out for every face
// (fghGenerateGeometryWithIndexArray), draws triangular faces with one glDrawArrays(GL_TRIANGLES),
// splits quads (0,1,2, 0,2,3) and pentagons (0,1,2, 0,2,4, 4,2,3) into triangles for one
// glDrawElements, and draws each face's outline as a GL_LINE_LOOP. The numbers are freeglut's
// float literals, written the same so that they round to the same floats.
struct Polyhedron {
  std::span<const float> corners;  // xyz
  std::span<const float> normals;  // xyz per face
  std::span<const uint8_t> faces;  // corner indices, `edges` per face
  int edges;
};

constexpr float kCubeCorners[] = {
    .5f, .5f, .5f,   -.5f, .5f, .5f,  -.5f, -.5f, .5f, .5f, -.5f, .5f,
    .5f, -.5f, -.5f, .5f, .5f, -.5f,  -.5f, .5f, -.5f, -.5f, -.5f, -.5f,
};
constexpr float kCubeNormals[] = {
    0.0f, 0.0f, 1.0f, 1.0f, 0.0f, 0.0f, 0.0f, 1.0f, 0.0f, -1.0f, 0.0f, 0.0f, 0.0f, -1.0f, 0.0f, 0.0f, 0.0f, -1.0f,
};
constexpr uint8_t kCubeFaces[] = {0, 1, 2, 3, 0, 3, 4, 5, 0, 5, 6, 1, 1, 6, 7, 2, 7, 4, 3, 2, 4, 7, 6, 5};

// A dodecahedron: two pentagons on each face of a cube, x = (sqrt(5) - 1) / 2, z = (1 + sqrt(5)) / 2.
constexpr float kDodecahedronCorners[] = {
    0.0f, 1.61803398875f, 0.61803398875f,    -1.0f, 1.0f, 1.0f,
    -0.61803398875f, 0.0f, 1.61803398875f,   0.61803398875f, 0.0f, 1.61803398875f,
    1.0f, 1.0f, 1.0f,                         0.0f, 1.61803398875f, -0.61803398875f,
    1.0f, 1.0f, -1.0f,                        0.61803398875f, 0.0f, -1.61803398875f,
    -0.61803398875f, 0.0f, -1.61803398875f,  -1.0f, 1.0f, -1.0f,
    0.0f, -1.61803398875f, 0.61803398875f,   1.0f, -1.0f, 1.0f,
    -1.0f, -1.0f, 1.0f,                       0.0f, -1.61803398875f, -0.61803398875f,
    -1.0f, -1.0f, -1.0f,                      1.0f, -1.0f, -1.0f,
    1.61803398875f, -0.61803398875f, 0.0f,   1.61803398875f, 0.61803398875f, 0.0f,
    -1.61803398875f, 0.61803398875f, 0.0f,   -1.61803398875f, -0.61803398875f, 0.0f,
};
constexpr float kDodecahedronNormals[] = {
    0.0f, 0.525731112119f, 0.850650808354f,   0.0f, 0.525731112119f, -0.850650808354f,
    0.0f, -0.525731112119f, 0.850650808354f,  0.0f, -0.525731112119f, -0.850650808354f,
    0.850650808354f, 0.0f, 0.525731112119f,   -0.850650808354f, 0.0f, 0.525731112119f,
    0.850650808354f, 0.0f, -0.525731112119f,  -0.850650808354f, 0.0f, -0.525731112119f,
    0.525731112119f, 0.850650808354f, 0.0f,   0.525731112119f, -0.850650808354f, 0.0f,
    -0.525731112119f, 0.850650808354f, 0.0f,  -0.525731112119f, -0.850650808354f, 0.0f,
};
constexpr uint8_t kDodecahedronFaces[] = {
    0,  1,  2,  3,  4,  5,  6,  7,  8,  9,  10, 11, 3,  2,  12, 13, 14, 8,  7,  15,
    3,  11, 16, 17, 4,  2,  1,  18, 19, 12, 7,  6,  17, 16, 15, 8,  14, 19, 18, 9,
    17, 6,  5,  0,  4,  16, 11, 10, 13, 15, 18, 1,  0,  5,  9,  19, 14, 13, 10, 12,
};

constexpr float kIcosahedronCorners[] = {
    1.0f, 0.0f, 0.0f,
    0.447213595500f, 0.894427191000f, 0.0f,
    0.447213595500f, 0.276393202252f, 0.850650808354f,
    0.447213595500f, -0.723606797748f, 0.525731112119f,
    0.447213595500f, -0.723606797748f, -0.525731112119f,
    0.447213595500f, 0.276393202252f, -0.850650808354f,
    -0.447213595500f, -0.894427191000f, 0.0f,
    -0.447213595500f, -0.276393202252f, 0.850650808354f,
    -0.447213595500f, 0.723606797748f, 0.525731112119f,
    -0.447213595500f, 0.723606797748f, -0.525731112119f,
    -0.447213595500f, -0.276393202252f, -0.850650808354f,
    -1.0f, 0.0f, 0.0f,
};
constexpr float kIcosahedronNormals[] = {
    0.760845213037948f, 0.470228201835026f, 0.341640786498800f,
    0.760845213036861f, -0.179611190632978f, 0.552786404500000f,
    0.760845213033849f, -0.581234022404097f, 0.0f,
    0.760845213036861f, -0.179611190632978f, -0.552786404500000f,
    0.760845213037948f, 0.470228201835026f, -0.341640786498800f,
    0.179611190628666f, 0.760845213037948f, 0.552786404498399f,
    0.179611190634277f, -0.290617011204044f, 0.894427191000000f,
    0.179611190633958f, -0.940456403667806f, 0.0f,
    0.179611190634278f, -0.290617011204044f, -0.894427191000000f,
    0.179611190628666f, 0.760845213037948f, -0.552786404498399f,
    -0.179611190633958f, 0.940456403667806f, 0.0f,
    -0.179611190634277f, 0.290617011204044f, 0.894427191000000f,
    -0.179611190628666f, -0.760845213037948f, 0.552786404498399f,
    -0.179611190628666f, -0.760845213037948f, -0.552786404498399f,
    -0.179611190634277f, 0.290617011204044f, -0.894427191000000f,
    -0.760845213036861f, 0.179611190632978f, -0.552786404500000f,
    -0.760845213033849f, 0.581234022404097f, 0.0f,
    -0.760845213036861f, 0.179611190632978f, 0.552786404500000f,
    -0.760845213037948f, -0.470228201835026f, 0.341640786498800f,
    -0.760845213037948f, -0.470228201835026f, -0.341640786498800f,
};
constexpr uint8_t kIcosahedronFaces[] = {
    0, 1, 2,  0, 2,  3, 0, 3,  4,  0,  4, 5,  0,  5, 1,  1,  8, 2,  2,  7, 3,  3,  6, 4,  4,  10, 5, 5, 9, 1,
    1, 9, 8,  2, 8,  7, 3, 7,  6,  4,  6, 10, 5,  10, 9, 11, 9, 10, 11, 8, 9,  11, 7, 8,  11, 6,  7, 11, 10, 6,
};

constexpr float kOctahedronCorners[] = {
    1.f, 0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, -1.f, 0.f, 0.f, 0.f, -1.f, 0.f, 0.f, 0.f, -1.f,
};
constexpr float kOctahedronNormals[] = {  // sqrt(1/3)
    0.577350269189f,  0.577350269189f,  0.577350269189f,  0.577350269189f,  0.577350269189f,  -0.577350269189f,
    0.577350269189f,  -0.577350269189f, 0.577350269189f,  0.577350269189f,  -0.577350269189f, -0.577350269189f,
    -0.577350269189f, 0.577350269189f,  0.577350269189f,  -0.577350269189f, 0.577350269189f,  -0.577350269189f,
    -0.577350269189f, -0.577350269189f, 0.577350269189f,  -0.577350269189f, -0.577350269189f, -0.577350269189f,
};
constexpr uint8_t kOctahedronFaces[] = {0, 1, 2, 0, 5, 1, 0, 2, 4, 0, 4, 5, 3, 2, 1, 3, 1, 5, 3, 4, 2, 3, 5, 4};

// r0 = (1, 0, 0), r1 = (-1/3, 2 sqrt(2)/3, 0), r2,3 = (-1/3, -sqrt(2)/3, +-sqrt(6)/3); each face's
// normal is minus the corner not on it.
constexpr float kTetrahedronCorners[] = {
    1.0f,            0.0f,            0.0f,
    -0.333333333333f, 0.942809041582f,  0.0f,
    -0.333333333333f, -0.471404520791f, 0.816496580928f,
    -0.333333333333f, -0.471404520791f, -0.816496580928f,
};
constexpr float kTetrahedronNormals[] = {
    -1.0f,           0.0f,            0.0f,
    0.333333333333f, -0.942809041582f, 0.0f,
    0.333333333333f, 0.471404520791f,  -0.816496580928f,
    0.333333333333f, 0.471404520791f,  0.816496580928f,
};
constexpr uint8_t kTetrahedronFaces[] = {1, 3, 2, 0, 2, 3, 0, 3, 1, 0, 1, 2};

constexpr Polyhedron kCube{kCubeCorners, kCubeNormals, kCubeFaces, 4};
constexpr Polyhedron kDodecahedron{kDodecahedronCorners, kDodecahedronNormals, kDodecahedronFaces, 5};
constexpr Polyhedron kIcosahedron{kIcosahedronCorners, kIcosahedronNormals, kIcosahedronFaces, 3};
constexpr Polyhedron kOctahedron{kOctahedronCorners, kOctahedronNormals, kOctahedronFaces, 3};
constexpr Polyhedron kTetrahedron{kTetrahedronCorners, kTetrahedronNormals, kTetrahedronFaces, 3};

// Every face's corners with the face's normal. Only the cube is scaled (fghCube multiplies when
// size != 1; size * c is c bit for bit when size == 1 anyway); the others are drawn as stored.
ShapeMesh polyhedron_arrays(const Polyhedron& p, float size = 1.0f) {
  ShapeMesh m;
  const std::size_t faces = p.faces.size() / static_cast<std::size_t>(p.edges);
  m.positions.reserve(p.faces.size() * 3);
  m.normals.reserve(p.faces.size() * 3);
  for (std::size_t f = 0; f < faces; ++f) {
    for (int k = 0; k < p.edges; ++k) {
      const float* c = &p.corners[3u * p.faces[f * static_cast<std::size_t>(p.edges) + static_cast<std::size_t>(k)]];
      push3(m.positions, size * c[0], size * c[1], size * c[2]);
      push3(m.normals, p.normals[3 * f], p.normals[3 * f + 1], p.normals[3 * f + 2]);
    }
  }
  return m;
}

ShapeMesh solid_polyhedron(const Polyhedron& p, float size = 1.0f) {
  ShapeMesh m = polyhedron_arrays(p, size);
  const uint32_t n = static_cast<uint32_t>(m.vertex_count());
  if (p.edges == 3) {
    m.draws.push_back(arrays(kTriangles, 0, n));
    return m;
  }
  constexpr uint32_t kQuad[] = {0, 1, 2, 0, 2, 3};
  constexpr uint32_t kPentagon[] = {0, 1, 2, 0, 2, 4, 4, 2, 3};
  const std::span<const uint32_t> split = p.edges == 4 ? std::span<const uint32_t>(kQuad) : kPentagon;
  std::vector<uint32_t> s;
  for (uint32_t first = 0; first < n; first += static_cast<uint32_t>(p.edges))
    for (uint32_t k : split) s.push_back(first + k);
  m.draws.push_back(elements(kTriangles, std::move(s)));
  return m;
}

ShapeMesh wire_polyhedron(const Polyhedron& p, float size = 1.0f) {
  ShapeMesh m = polyhedron_arrays(p, size);
  const uint32_t e = static_cast<uint32_t>(p.edges);
  for (uint32_t first = 0; first < m.vertex_count(); first += e) m.draws.push_back(arrays(kLineLoop, first, e));
  return m;
}

// ---------------------------------------------------------------------------------------------
// Teapot. Control-point data: the Utah teapot as distributed by Philip Schneider / Juhana Kouhia
// (teasetorig, 1990), in the form freeglut 3.4.0 ships it in fg_teapot_data.h (deduplicated
// control points, a bottom added, 4 rotated + 2 mirrored patch groups). Transcribed as data.
// 10 input patches x 16 control-point indices (row-major 4x4).
constexpr int kTeapotPatches[10][16] = {
    {  0,   1,   2,   3,   4,   5,   6,   7,   8,   9,  10,  11,  12,  13,  14,  15},
    { 12,  13,  14,  15,  16,  17,  18,  19,  20,  21,  22,  23,  24,  25,  26,  27},
    { 24,  25,  26,  27,  28,  29,  30,  31,  32,  33,  34,  35,  36,  37,  38,  39},
    { 40,  41,  42,  40,  43,  44,  45,  46,  47,  47,  47,  47,  48,  49,  50,  51},
    { 48,  49,  50,  51,  52,  53,  54,  55,  56,  57,  58,  59,  60,  61,  62,  63},
    { 64,  64,  64,  64,  65,  66,  67,  68,  69,  70,  71,  72,  39,  38,  37,  36},
    { 73,  74,  75,  76,  77,  78,  79,  80,  81,  82,  83,  84,  85,  86,  87,  88},
    { 85,  86,  87,  88,  89,  90,  91,  92,  93,  94,  95,  96,  97,  98,  99, 100},
    {101, 102, 103, 104, 105, 106, 107, 108, 109, 110, 111, 112, 113, 114, 115, 116},
    {113, 114, 115, 116, 117, 118, 119, 120, 121, 122, 123, 124, 125, 126, 127, 128},
};
// 129 control points (x, y, z) in the dataset's own Z-up frame.
constexpr float kTeapotPoints[129][3] = {
    {1.4f, 0.0f, 2.4f}, {1.4f, -0.784f, 2.4f},
    {0.784f, -1.4f, 2.4f}, {0.0f, -1.4f, 2.4f},
    {1.3375f, 0.0f, 2.53125f}, {1.3375f, -0.749f, 2.53125f},
    {0.749f, -1.3375f, 2.53125f}, {0.0f, -1.3375f, 2.53125f},
    {1.4375f, 0.0f, 2.53125f}, {1.4375f, -0.805f, 2.53125f},
    {0.805f, -1.4375f, 2.53125f}, {0.0f, -1.4375f, 2.53125f},
    {1.5f, 0.0f, 2.4f}, {1.5f, -0.84f, 2.4f},
    {0.84f, -1.5f, 2.4f}, {0.0f, -1.5f, 2.4f},
    {1.75f, 0.0f, 1.875f}, {1.75f, -0.98f, 1.875f},
    {0.98f, -1.75f, 1.875f}, {0.0f, -1.75f, 1.875f},
    {2.0f, 0.0f, 1.35f}, {2.0f, -1.12f, 1.35f},
    {1.12f, -2.0f, 1.35f}, {0.0f, -2.0f, 1.35f},
    {2.0f, 0.0f, 0.9f}, {2.0f, -1.12f, 0.9f},
    {1.12f, -2.0f, 0.9f}, {0.0f, -2.0f, 0.9f},
    {2.0f, 0.0f, 0.45f}, {2.0f, -1.12f, 0.45f},
    {1.12f, -2.0f, 0.45f}, {0.0f, -2.0f, 0.45f},
    {1.5f, 0.0f, 0.225f}, {1.5f, -0.84f, 0.225f},
    {0.84f, -1.5f, 0.225f}, {0.0f, -1.5f, 0.225f},
    {1.5f, 0.0f, 0.15f}, {1.5f, -0.84f, 0.15f},
    {0.84f, -1.5f, 0.15f}, {0.0f, -1.5f, 0.15f},
    {0.0f, 0.0f, 3.15f}, {0.0f, -0.002f, 3.15f},
    {0.002f, 0.0f, 3.15f}, {0.8f, 0.0f, 3.15f},
    {0.8f, -0.45f, 3.15f}, {0.45f, -0.8f, 3.15f},
    {0.0f, -0.8f, 3.15f}, {0.0f, 0.0f, 2.85f},
    {0.2f, 0.0f, 2.7f}, {0.2f, -0.112f, 2.7f},
    {0.112f, -0.2f, 2.7f}, {0.0f, -0.2f, 2.7f},
    {0.4f, 0.0f, 2.55f}, {0.4f, -0.224f, 2.55f},
    {0.224f, -0.4f, 2.55f}, {0.0f, -0.4f, 2.55f},
    {1.3f, 0.0f, 2.55f}, {1.3f, -0.728f, 2.55f},
    {0.728f, -1.3f, 2.55f}, {0.0f, -1.3f, 2.55f},
    {1.3f, 0.0f, 2.4f}, {1.3f, -0.728f, 2.4f},
    {0.728f, -1.3f, 2.4f}, {0.0f, -1.3f, 2.4f},
    {0.0f, 0.0f, 0.0f}, {0.0f, -1.425f, 0.0f},
    {0.798f, -1.425f, 0.0f}, {1.425f, -0.798f, 0.0f},
    {1.425f, 0.0f, 0.0f}, {0.0f, -1.5f, 0.075f},
    {0.84f, -1.5f, 0.075f}, {1.5f, -0.84f, 0.075f},
    {1.5f, 0.0f, 0.075f}, {-1.6f, 0.0f, 2.025f},
    {-1.6f, -0.3f, 2.025f}, {-1.5f, -0.3f, 2.25f},
    {-1.5f, 0.0f, 2.25f}, {-2.3f, 0.0f, 2.025f},
    {-2.3f, -0.3f, 2.025f}, {-2.5f, -0.3f, 2.25f},
    {-2.5f, 0.0f, 2.25f}, {-2.7f, 0.0f, 2.025f},
    {-2.7f, -0.3f, 2.025f}, {-3.0f, -0.3f, 2.25f},
    {-3.0f, 0.0f, 2.25f}, {-2.7f, 0.0f, 1.8f},
    {-2.7f, -0.3f, 1.8f}, {-3.0f, -0.3f, 1.8f},
    {-3.0f, 0.0f, 1.8f}, {-2.7f, 0.0f, 1.575f},
    {-2.7f, -0.3f, 1.575f}, {-3.0f, -0.3f, 1.35f},
    {-3.0f, 0.0f, 1.35f}, {-2.5f, 0.0f, 1.125f},
    {-2.5f, -0.3f, 1.125f}, {-2.65f, -0.3f, 0.9375f},
    {-2.65f, 0.0f, 0.9375f}, {-2.0f, 0.0f, 0.9f},
    {-2.0f, -0.3f, 0.9f}, {-1.9f, -0.3f, 0.6f},
    {-1.9f, 0.0f, 0.6f}, {1.7f, 0.0f, 1.425f},
    {1.7f, -0.66f, 1.425f}, {1.7f, -0.66f, 0.6f},
    {1.7f, 0.0f, 0.6f}, {2.6f, 0.0f, 1.425f},
    {2.6f, -0.66f, 1.425f}, {3.1f, -0.66f, 0.825f},
    {3.1f, 0.0f, 0.825f}, {2.3f, 0.0f, 2.1f},
    {2.3f, -0.25f, 2.1f}, {2.4f, -0.25f, 2.025f},
    {2.4f, 0.0f, 2.025f}, {2.7f, 0.0f, 2.4f},
    {2.7f, -0.25f, 2.4f}, {3.3f, -0.25f, 2.4f},
    {3.3f, 0.0f, 2.4f}, {2.8f, 0.0f, 2.475f},
    {2.8f, -0.25f, 2.475f}, {3.525f, -0.25f, 2.49375f},
    {3.525f, 0.0f, 2.49375f}, {2.9f, 0.0f, 2.475f},
    {2.9f, -0.15f, 2.475f}, {3.45f, -0.15f, 2.5125f},
    {3.45f, 0.0f, 2.5125f}, {2.8f, 0.0f, 2.4f},
    {2.8f, -0.15f, 2.4f}, {3.2f, -0.15f, 2.4f},
    {3.2f, 0.0f, 2.4f},
};

constexpr int kTeapotInputPatches = 10;
constexpr int kTeapotOutputPatches = 6 * 4 + 4 * 2;  // rim, body x2, lid x2, bottom: 4 rotations;
                                                     // handle x2, spout x2: original + mirror
constexpr int kSolidSubdivisions = 8;
constexpr int kWireSubdivisions = 10;
constexpr float kTeapotZOffset = 1.575f;

// Cubic Bernstein basis B_k(t) and its derivative at t = s/(n-1), s = 0..n-1.
struct Bernstein {
  std::vector<std::array<float, 4>> b0, b1;
};

void bernstein3(int k, float x, float& r0, float& r1) {
  const float ix = 1.f - x;
  float t;
  switch (k) {
    case 0:
      t = ix * ix;
      r0 = ix * t;
      r1 = -3.f * t;
      break;
    case 1:
      t = ix * ix;
      r0 = 3.f * x * t;
      r1 = 3.f * t - 6.f * x * ix;
      break;
    case 2:
      t = x * x;
      r0 = 3.f * t * ix;
      r1 = 6.f * x * ix - 3.f * t;
      break;
    default:
      t = x * x;
      r0 = x * t;
      r1 = 3.f * t;
      break;
  }
}

Bernstein bernstein_table(int n) {
  Bernstein b;
  b.b0.resize(static_cast<std::size_t>(n));
  b.b1.resize(static_cast<std::size_t>(n));
  for (int s = 0; s < n; ++s) {
    const float x = static_cast<float>(s) / (static_cast<float>(n) - 1.f);
    for (int k = 0; k < 4; ++k) bernstein3(k, x, b.b0[s][k], b.b1[s][k]);
  }
  return b;
}

// Copies of one evaluated patch (n x n grid of xyz triples starting at `src`), appended to `out`.
// Rotations about +y by 90, 180, 270 degrees: (z, y, -x), (-x, y, -z), (-z, y, x).
void append_rotations(std::vector<float>& out, std::size_t src, int n) {
  const std::size_t vals = static_cast<std::size_t>(n) * static_cast<std::size_t>(n) * 3;
  for (int q = 1; q <= 3; ++q) {
    for (std::size_t o = 0; o < vals; o += 3) {
      const float x = out[src + o], y = out[src + o + 1], z = out[src + o + 2];
      if (q == 1) push3(out, z, y, -x);
      if (q == 2) push3(out, -x, y, -z);
      if (q == 3) push3(out, -z, y, x);
    }
  }
}

// Mirror across z = 0, with the grid rows in reverse order so the copy keeps the original's
// winding relative to its normals (clockwise, like every teapot triangle).
void append_mirror(std::vector<float>& out, std::size_t src, int n) {
  const std::size_t row = static_cast<std::size_t>(n) * 3;
  for (int u = 0; u < n; ++u) {
    const std::size_t from = src + static_cast<std::size_t>(n - 1 - u) * row;
    for (std::size_t i = 0; i < row; i += 3) push3(out, out[from + i], out[from + i + 1], -out[from + i + 2]);
  }
}

// Positions and normals of the 32 output patches, each an n x n grid (row u, column v) at
// vertex index (patch*n + u)*n + v. `normal_scale` is the scale the normals are evaluated at.
void teapot_arrays(float scale, float normal_scale, int n, ShapeMesh& m) {
  const Bernstein b = bernstein_table(n);
  const std::size_t per_patch = static_cast<std::size_t>(n) * static_cast<std::size_t>(n) * 3;
  m.positions.reserve(per_patch * kTeapotOutputPatches);
  m.normals.reserve(per_patch * kTeapotOutputPatches);

  for (int p = 0; p < kTeapotInputPatches; ++p) {
    // Control points in GLUT's frame: the dataset is Z-up and sits on z = 0; GLUT's teapot is
    // Y-up, centred on the origin and half the dataset's size.
    float cp[2][4][4][3];  // [0]: at `scale` (positions), [1]: at `normal_scale` (normals)
    for (int w = 0; w < 2; ++w) {
      const float s = w == 0 ? scale : normal_scale;
      for (int i = 0; i < 16; ++i) {
        const float* d = kTeapotPoints[kTeapotPatches[p][i]];
        cp[w][i / 4][i % 4][0] = d[0] * s / 2.f;
        cp[w][i / 4][i % 4][1] = (d[2] - kTeapotZOffset) * s / 2.f;
        cp[w][i / 4][i % 4][2] = -d[1] * s / 2.f;
      }
    }

    const std::size_t start = m.positions.size();
    for (int u = 0; u < n; ++u) {
      for (int v = 0; v < n; ++v) {
        float pos[3] = {0.f, 0.f, 0.f};
        for (int i = 0; i <= 3; ++i) {
          float row[3] = {0.f, 0.f, 0.f};
          for (int j = 0; j <= 3; ++j)
            for (int k = 0; k < 3; ++k) row[k] += b.b0[v][j] * cp[0][i][j][k];
          for (int k = 0; k < 3; ++k) pos[k] += b.b0[u][i] * row[k];
        }
        push3(m.positions, pos[0], pos[1], pos[2]);

        // Normal: cross product of the two partial derivatives, normalised.
        float du[3] = {0.f, 0.f, 0.f}, dv[3] = {0.f, 0.f, 0.f};
        for (int i = 0; i <= 3; ++i) {
          float row[3] = {0.f, 0.f, 0.f}, row_d[3] = {0.f, 0.f, 0.f};
          for (int j = 0; j <= 3; ++j) {
            for (int k = 0; k < 3; ++k) row[k] += b.b0[v][j] * cp[1][i][j][k];
            for (int k = 0; k < 3; ++k) row_d[k] += b.b1[v][j] * cp[1][i][j][k];
          }
          for (int k = 0; k < 3; ++k) dv[k] += b.b0[u][i] * row_d[k];
          for (int k = 0; k < 3; ++k) du[k] += b.b1[u][i] * row[k];
        }
        float nx = dv[1] * du[2] - dv[2] * du[1];
        float ny = dv[2] * du[0] - dv[0] * du[2];
        float nz = dv[0] * du[1] - dv[1] * du[0];
        const float len = static_cast<float>(std::sqrt(static_cast<double>(nx * nx + ny * ny + nz * nz)));
        nx /= len;
        ny /= len;
        nz /= len;
        push3(m.normals, nx, ny, nz);
      }
    }
    // The lid's knob tip (patch 3) and the bottom's centre (patch 5) collapse their first grid
    // row to a point, where the cross product is useless: that row gets +y resp. -y.
    if (p == 3 || p == 5) {
      for (int v = 0; v < n; ++v) {
        float* nv = &m.normals[start + static_cast<std::size_t>(v) * 3];
        nv[0] = 0.f;
        nv[1] = p == 3 ? 1.f : -1.f;
        nv[2] = 0.f;
      }
    }
    if (p < 6) {
      append_rotations(m.positions, start, n);
      append_rotations(m.normals, start, n);
    } else {
      append_mirror(m.positions, start, n);
      append_mirror(m.normals, start, n);
    }
  }
}

}  // namespace

// ---------------------------------------------------------------------------------------------

ShapeMesh glut_solid_sphere(double radius, int slices, int stacks) {
  ShapeMesh m;
  if (!sphere_arrays(static_cast<float>(radius), slices, stacks, m)) return m;
  const long last = static_cast<long>(m.vertex_count()) - 1;
  // One triangle strip per stack: the north cap fans around vertex 0, each middle band zips ring
  // i+1 (below) with ring i, the south cap fans around the last vertex; each strip closes by
  // repeating its first pair.
  {
    std::vector<uint32_t> s;
    for (int j = 0; j < slices; ++j) {
      s.push_back(ushort_index(j + 1));
      s.push_back(0);
    }
    s.push_back(1);
    s.push_back(0);
    m.draws.push_back(elements(kTriangleStrip, std::move(s)));
  }
  for (int i = 0; i < stacks - 2; ++i) {
    const long ring = 1 + static_cast<long>(i) * slices;
    std::vector<uint32_t> s;
    for (int j = 0; j < slices; ++j) {
      s.push_back(ushort_index(ring + j + slices));
      s.push_back(ushort_index(ring + j));
    }
    s.push_back(ushort_index(ring + slices));
    s.push_back(ushort_index(ring));
    m.draws.push_back(elements(kTriangleStrip, std::move(s)));
  }
  {
    const long ring = 1 + static_cast<long>(stacks - 2) * slices;
    std::vector<uint32_t> s;
    for (int j = 0; j < slices; ++j) {
      s.push_back(ushort_index(last));
      s.push_back(ushort_index(ring + j));
    }
    s.push_back(ushort_index(last));
    s.push_back(ushort_index(ring));
    m.draws.push_back(elements(kTriangleStrip, std::move(s)));
  }
  return m;
}

ShapeMesh glut_wire_sphere(double radius, int slices, int stacks) {
  ShapeMesh m;
  if (!sphere_arrays(static_cast<float>(radius), slices, stacks, m)) return m;
  const long last = static_cast<long>(m.vertex_count()) - 1;
  // Meridians first (pole to pole line strips), then the parallels (line loops).
  for (int i = 0; i < slices; ++i) {
    std::vector<uint32_t> s;
    s.push_back(0);
    for (int j = 0; j < stacks - 1; ++j) s.push_back(ushort_index(1 + i + static_cast<long>(j) * slices));
    s.push_back(ushort_index(last));
    m.draws.push_back(elements(kLineStrip, std::move(s)));
  }
  for (int i = 0; i < stacks - 1; ++i) {
    std::vector<uint32_t> s;
    for (int j = 0; j < slices; ++j) s.push_back(ushort_index(1 + static_cast<long>(i) * slices + j));
    m.draws.push_back(elements(kLineLoop, std::move(s)));
  }
  return m;
}

ShapeMesh glut_solid_cone(double base, double height, int slices, int stacks) {
  ShapeMesh m;
  if (!cone_arrays(static_cast<float>(base), static_cast<float>(height), slices, stacks, m)) return m;
  // Strip 0 covers the base cap around vertex 0; strip i+1 zips side ring i with ring i+1.
  {
    std::vector<uint32_t> s;
    for (int j = 0; j < slices; ++j) {
      s.push_back(0);
      s.push_back(ushort_index(j + 1));
    }
    s.push_back(0);
    s.push_back(1);
    m.draws.push_back(elements(kTriangleStrip, std::move(s)));
  }
  for (int i = 0; i < stacks; ++i) {
    const long ring = 1 + static_cast<long>(i + 1) * slices;
    std::vector<uint32_t> s;
    for (int j = 0; j < slices; ++j) {
      s.push_back(ushort_index(ring + j));
      s.push_back(ushort_index(ring + j + slices));
    }
    s.push_back(ushort_index(ring));
    s.push_back(ushort_index(ring + slices));
    m.draws.push_back(elements(kTriangleStrip, std::move(s)));
  }
  return m;
}

ShapeMesh glut_wire_cone(double base, double height, int slices, int stacks) {
  ShapeMesh m;
  if (!cone_arrays(static_cast<float>(base), static_cast<float>(height), slices, stacks, m)) return m;
  // One GL_LINES call with a segment per slice from the base side ring to the apex ring, then a
  // loop for each side ring except the apex ring. The base cap vertices are never drawn.
  {
    std::vector<uint32_t> s;
    for (int i = 0; i < slices; ++i) {
      s.push_back(ushort_index(1 + i + static_cast<long>(slices)));
      s.push_back(ushort_index(1 + i + static_cast<long>(stacks + 1) * slices));
    }
    m.draws.push_back(elements(kLines, std::move(s)));
  }
  for (int i = 0; i < stacks; ++i) {
    const long ring = 1 + static_cast<long>(i + 1) * slices;
    std::vector<uint32_t> s;
    for (int j = 0; j < slices; ++j) s.push_back(ushort_index(ring + j));
    m.draws.push_back(elements(kLineLoop, std::move(s)));
  }
  return m;
}

ShapeMesh glut_solid_torus(double inner_radius, double outer_radius, int sides, int rings) {
  ShapeMesh m;
  if (!torus_arrays(static_cast<float>(inner_radius), static_cast<float>(outer_radius), sides, rings, m)) return m;
  // One strip per side band, running all the way round the rings and closing on ring 0; the last
  // band pairs side sides-1 with side 0.
  for (int i = 0; i < sides; ++i) {
    const long next = i == sides - 1 ? -static_cast<long>(i) : 1;
    std::vector<uint32_t> s;
    for (int j = 0; j < rings; ++j) {
      const long v = static_cast<long>(j) * sides + i;
      s.push_back(ushort_index(v));
      s.push_back(ushort_index(v + next));
    }
    s.push_back(ushort_index(i));
    s.push_back(ushort_index(i + next));
    m.draws.push_back(elements(kTriangleStrip, std::move(s)));
  }
  return m;
}

ShapeMesh glut_wire_torus(double inner_radius, double outer_radius, int sides, int rings) {
  ShapeMesh m;
  if (!torus_arrays(static_cast<float>(inner_radius), static_cast<float>(outer_radius), sides, rings, m)) return m;
  // A loop round the tube for every ring, then a loop round the z axis for every side.
  for (int j = 0; j < rings; ++j) {
    std::vector<uint32_t> s;
    for (int i = 0; i < sides; ++i) s.push_back(ushort_index(static_cast<long>(j) * sides + i));
    m.draws.push_back(elements(kLineLoop, std::move(s)));
  }
  for (int i = 0; i < sides; ++i) {
    std::vector<uint32_t> s;
    for (int j = 0; j < rings; ++j) s.push_back(ushort_index(static_cast<long>(j) * sides + i));
    m.draws.push_back(elements(kLineLoop, std::move(s)));
  }
  return m;
}

ShapeMesh glut_solid_cube(double size) { return solid_polyhedron(kCube, static_cast<float>(size)); }
ShapeMesh glut_wire_cube(double size) { return wire_polyhedron(kCube, static_cast<float>(size)); }
ShapeMesh glut_solid_tetrahedron() { return solid_polyhedron(kTetrahedron); }
ShapeMesh glut_wire_tetrahedron() { return wire_polyhedron(kTetrahedron); }
ShapeMesh glut_solid_octahedron() { return solid_polyhedron(kOctahedron); }
ShapeMesh glut_wire_octahedron() { return wire_polyhedron(kOctahedron); }
ShapeMesh glut_solid_dodecahedron() { return solid_polyhedron(kDodecahedron); }
ShapeMesh glut_wire_dodecahedron() { return wire_polyhedron(kDodecahedron); }
ShapeMesh glut_solid_icosahedron() { return solid_polyhedron(kIcosahedron); }
ShapeMesh glut_wire_icosahedron() { return wire_polyhedron(kIcosahedron); }

ShapeMesh glut_solid_teapot(double size) { return glut_solid_teapot(size, size); }
ShapeMesh glut_wire_teapot(double size) { return glut_wire_teapot(size, size); }

ShapeMesh glut_solid_teapot(double size, double first_call_size) {
  constexpr int n = kSolidSubdivisions;
  ShapeMesh m;
  teapot_arrays(static_cast<float>(size), static_cast<float>(first_call_size), n, m);
  // Texture coordinates (u, v) = (row, column) / (n - 1), the same for every patch.
  m.texcoords.reserve(static_cast<std::size_t>(n) * n * 2 * kTeapotOutputPatches);
  for (int p = 0; p < kTeapotOutputPatches; ++p) {
    for (int r = 0; r < n; ++r) {
      for (int c = 0; c < n; ++c) {
        m.texcoords.push_back(static_cast<float>(r) / (static_cast<float>(n) - 1.f));
        m.texcoords.push_back(static_cast<float>(c) / (static_cast<float>(n) - 1.f));
      }
    }
  }
  // Two triangles per grid cell: (a, a+n, a+n+1) and (a, a+n+1, a+1); one call for everything.
  std::vector<uint32_t> s;
  s.reserve(static_cast<std::size_t>(n - 1) * (n - 1) * 6 * kTeapotOutputPatches);
  for (int p = 0; p < kTeapotOutputPatches; ++p) {
    for (int r = 0; r < n - 1; ++r) {
      for (int c = 0; c < n - 1; ++c) {
        const uint32_t a = static_cast<uint32_t>((p * n + r) * n + c);
        for (uint32_t v : {a, a + n, a + n + 1, a, a + n + 1, a + 1}) s.push_back(v);
      }
    }
  }
  m.draws.push_back(elements(kTriangles, std::move(s)));
  return m;
}

ShapeMesh glut_wire_teapot(double size, double first_call_size) {
  constexpr int n = kWireSubdivisions;
  ShapeMesh m;
  teapot_arrays(static_cast<float>(size), static_cast<float>(first_call_size), n, m);
  // Line strips: for every patch each grid column (fixed v, along u), then for every patch each
  // grid row (fixed u, along v).
  for (int p = 0; p < kTeapotOutputPatches; ++p) {
    for (int c = 0; c < n; ++c) {
      std::vector<uint32_t> s;
      for (int r = 0; r < n; ++r) s.push_back(static_cast<uint32_t>((p * n + r) * n + c));
      m.draws.push_back(elements(kLineStrip, std::move(s)));
    }
  }
  for (int p = 0; p < kTeapotOutputPatches; ++p) {
    for (int r = 0; r < n; ++r) {
      std::vector<uint32_t> s;
      for (int c = 0; c < n; ++c) s.push_back(static_cast<uint32_t>((p * n + r) * n + c));
      m.draws.push_back(elements(kLineStrip, std::move(s)));
    }
  }
  return m;
}

ShapeMesh glut_shape(const Call& c, double* first_solid_teapot, double* first_wire_teapot) {
  const auto r = [&](int i) { return c.args[i].real; };
  const auto n = [&](int i) { return static_cast<int>(c.args[i].integer); };
  switch (c.fn) {
    case Fn::glutSolidSphere: return glut_solid_sphere(r(0), n(1), n(2));
    case Fn::glutWireSphere: return glut_wire_sphere(r(0), n(1), n(2));
    case Fn::glutSolidTorus: return glut_solid_torus(r(0), r(1), n(2), n(3));
    case Fn::glutWireTorus: return glut_wire_torus(r(0), r(1), n(2), n(3));
    case Fn::glutSolidCube: return glut_solid_cube(r(0));
    case Fn::glutWireCube: return glut_wire_cube(r(0));
    case Fn::glutSolidTetrahedron: return glut_solid_tetrahedron();
    case Fn::glutWireTetrahedron: return glut_wire_tetrahedron();
    case Fn::glutSolidOctahedron: return glut_solid_octahedron();
    case Fn::glutWireOctahedron: return glut_wire_octahedron();
    case Fn::glutSolidDodecahedron: return glut_solid_dodecahedron();
    case Fn::glutWireDodecahedron: return glut_wire_dodecahedron();
    case Fn::glutSolidIcosahedron: return glut_solid_icosahedron();
    case Fn::glutWireIcosahedron: return glut_wire_icosahedron();

    case Fn::glutSolidCone: return glut_solid_cone(r(0), r(1), n(2), n(3));
    case Fn::glutWireCone: return glut_wire_cone(r(0), r(1), n(2), n(3));
    case Fn::glutSolidTeapot:
      // freeglut computes teapot normals once per process, at the first call's size.
      if (*first_solid_teapot != *first_solid_teapot) *first_solid_teapot = r(0);  // NaN: unset
      return glut_solid_teapot(r(0), *first_solid_teapot);
    case Fn::glutWireTeapot:
      if (*first_wire_teapot != *first_wire_teapot) *first_wire_teapot = r(0);
      return glut_wire_teapot(r(0), *first_wire_teapot);
    default:
      return {};
  }
}

}  // namespace fl::scenes

namespace fl::scenes {

uint64_t glut_shape_vertices(const Call& c) {
  const auto n = [&](int i) { return c.args[i].integer; };
  const auto count = [](int64_t a, int64_t b) {
    return a > 0 && b > 0 ? static_cast<uint64_t>(a) * static_cast<uint64_t>(b) : uint64_t{0};
  };
  switch (c.fn) {
    case Fn::glutSolidSphere:
    case Fn::glutWireSphere:  // the poles and stacks - 1 rings of slices
      return n(2) < 2 ? 0 : count(n(1), n(2) - 1) + 2;
    case Fn::glutSolidCone:
    case Fn::glutWireCone:  // the base centre, the cap ring and stacks + 1 side rings
      return n(3) < 1 ? 0 : count(n(2), n(3) + 2) + 1;
    case Fn::glutSolidTorus:
    case Fn::glutWireTorus:
      return n(2) < 2 || n(3) < 2 ? 0 : count(n(2), n(3));
    default:
      return 0;  // the cube, the platonic solids and the teapot have a fixed size
  }
}

}  // namespace fl::scenes
