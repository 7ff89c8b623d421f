// Writing images: RGBA8 PNG (top row first) and float RGBA (+ depth) OpenEXR. Every file is
// written whole or not at all: to a temporary file beside it, then renamed.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "fixedlight/conformance/reference.h"
#include "fixedlight/raster/rasterizer.h"

namespace fl::conformance {

// An RGBA8 image with row 0 at the BOTTOM (GL's window orientation, OSMesa's buffer layout).
struct Rgba8Image {
  int width = 0, height = 0;
  std::vector<uint8_t> rgba;
};

// A float RGBA image (row 0 at the bottom) with an optional depth channel.
struct FloatImage {
  int width = 0, height = 0;
  std::vector<float> rgba;
  std::vector<float> depth;  // width * height, or empty
};

// The engine's framebuffer (row 0 at the top) as images (row 0 at the bottom): the RGBA8 bytes,
// and the colour before quantisation (plus depth as z in [0, 1]) in float.
Rgba8Image to_rgba8_image(const raster::Framebuffer& fb);
FloatImage to_float_image(const raster::Framebuffer& fb);
// A reference frame (already row 0 at the bottom) as images: its bytes, and bytes / 255 with
// depth / (2^24 - 1) in float.
Rgba8Image to_rgba8_image(const Frame& frame);
FloatImage to_float_image(const Frame& frame);

// Throw std::runtime_error naming the file on failure; nothing is left behind then.
void write_png(const std::filesystem::path& file, const Rgba8Image& image);
void write_exr(const std::filesystem::path& file, const FloatImage& image);

// Reading back (tests, tools): a non-interlaced 8-bit RGBA or RGB PNG (RGB read as opaque), and
// an EXR's R, G, B, A (and Z when present) float channels; both as images with row 0 at the
// bottom. Throw
// std::runtime_error naming the file and what is wrong with it.
Rgba8Image read_png(const std::filesystem::path& file);
FloatImage read_exr(const std::filesystem::path& file);

// Writes bytes to an output the user named (output_file.cpp): a regular file, a new path or the
// file a given symbolic link names through a temporary file (mkstemp, in its folder) and a
// rename, so that it is whole or not at all; a device, a pipe or "-" (standard output) in
// place; a folder refused. Temporary files are removed on SIGTERM, SIGINT and SIGHUP. Throws
// std::runtime_error naming the file and the reason. The PNG and EXR writers end here too.
void write_output(const std::filesystem::path& file, const std::string& bytes);
void write_file_atomically(const std::filesystem::path& file, const std::string& bytes);  // = write_output

// Scratch space a run makes for itself (`fixedlight random`'s candidate scenes): a fresh folder
// in the system's temporary folder, PREFIX plus six random characters (mkdtemp: private, never a
// pre-made one).
std::filesystem::path make_scratch_folder(const std::string& prefix);
// While it lives, `path` is removed if SIGTERM, SIGINT or SIGHUP ends the process: a File by
// unlink; a Tree (a scratch or staging folder) after every file, with all it holds (files and
// folders of its own, eight levels at most), with system calls only, as a signal handler may. It
// does not remove anything otherwise: the owner does, when done.
class RemovedOnSignal {
 public:
  enum class Kind { File, Tree };
  explicit RemovedOnSignal(const std::filesystem::path& path, Kind kind = Kind::File);
  ~RemovedOnSignal();
  RemovedOnSignal(const RemovedOnSignal&) = delete;
  RemovedOnSignal& operator=(const RemovedOnSignal&) = delete;

 private:
  int slot_;
};

}  // namespace fl::conformance
