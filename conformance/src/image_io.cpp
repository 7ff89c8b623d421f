// PNG through libpng, EXR through OpenEXR, both encoded in memory and written by write_output.
#include "fixedlight/conformance/image_io.h"

#include "fixedlight/raster/raster_constants.h"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfIO.h>
#include <ImfOutputFile.h>
#include <png.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <system_error>

namespace fl::conformance {
namespace {

// PNG bytes gathered in memory (png_set_write_fn), written by write_output.
void png_append(png_structp png, png_bytep data, png_size_t n) {
  static_cast<std::string*>(png_get_io_ptr(png))->append(reinterpret_cast<const char*>(data), n);
}
void png_no_flush(png_structp) {}

// EXR bytes gathered in memory, written by write_output.
class StringOStream final : public Imf::OStream {
 public:
  StringOStream() : Imf::OStream("memory") {}
  void write(const char c[], int n) override {
    const std::size_t end = pos_ + static_cast<std::size_t>(n);
    if (bytes_.size() < end) bytes_.resize(end);
    std::memcpy(bytes_.data() + pos_, c, static_cast<std::size_t>(n));
    pos_ = end;
  }
  uint64_t tellp() override { return pos_; }
  void seekp(uint64_t pos) override { pos_ = static_cast<std::size_t>(pos); }
  std::string& bytes() { return bytes_; }

 private:
  std::string bytes_;
  std::size_t pos_ = 0;
};

struct PngWriter {
  png_structp png = nullptr;
  png_infop info = nullptr;
  ~PngWriter() {
    if (png) png_destroy_write_struct(&png, info ? &info : nullptr);
  }
};

struct PngReader {
  png_structp png = nullptr;
  png_infop info = nullptr;
  FILE* fp = nullptr;
  ~PngReader() {
    if (png) png_destroy_read_struct(&png, info ? &info : nullptr, nullptr);
    if (fp) std::fclose(fp);
  }
};

}  // namespace

Rgba8Image to_rgba8_image(const raster::Framebuffer& fb) {
  Rgba8Image img{fb.width, fb.height, std::vector<uint8_t>(fb.rgba8.size())};
  for (int y = 0; y < fb.height; ++y)
    std::copy_n(&fb.rgba8[fb.index(0, fb.height - 1 - y) * 4], static_cast<std::size_t>(fb.width) * 4,
                &img.rgba[static_cast<std::size_t>(y) * fb.width * 4]);
  return img;
}

FloatImage to_float_image(const raster::Framebuffer& fb) {
  if (fb.rgba_float.size() != fb.rgba8.size())
    throw std::logic_error("to_float_image: the framebuffer was rendered without its float colours (float_colors off)");
  FloatImage img;
  img.width = fb.width;
  img.height = fb.height;
  img.rgba.resize(fb.rgba_float.size());
  if (fb.has_depth) img.depth.resize(fb.depth.size());
  for (int y = 0; y < fb.height; ++y) {
    const std::size_t src = fb.index(0, fb.height - 1 - y), dst = static_cast<std::size_t>(y) * fb.width;
    std::copy_n(&fb.rgba_float[src * 4], static_cast<std::size_t>(fb.width) * 4, &img.rgba[dst * 4]);
    if (fb.has_depth)
      for (int x = 0; x < fb.width; ++x) img.depth[dst + x] = float(fb.depth[src + x] / double(raster::kDepthMax));
  }
  return img;
}

Rgba8Image to_rgba8_image(const Frame& frame) { return {frame.width, frame.height, frame.rgba}; }

FloatImage to_float_image(const Frame& frame) {
  FloatImage img;
  img.width = frame.width;
  img.height = frame.height;
  img.rgba.resize(frame.rgba.size());
  for (std::size_t i = 0; i < frame.rgba.size(); ++i) img.rgba[i] = frame.rgba[i] / raster::kColorMax;
  img.depth.resize(frame.depth.size());
  for (std::size_t i = 0; i < frame.depth.size(); ++i) img.depth[i] = float(frame.depth[i] / double(raster::kDepthMax));
  return img;
}

void write_file_atomically(const std::filesystem::path& file, const std::string& bytes) { write_output(file, bytes); }

void write_png(const std::filesystem::path& file, const Rgba8Image& image) {
  std::string bytes;
  {
    PngWriter w;
    w.png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
    w.info = w.png ? png_create_info_struct(w.png) : nullptr;
    bool failed = !w.png || !w.info;
    if (!failed && setjmp(png_jmpbuf(w.png))) failed = true;
    if (!failed) {
      png_set_write_fn(w.png, &bytes, png_append, png_no_flush);
      png_set_IHDR(w.png, w.info, static_cast<png_uint_32>(image.width), static_cast<png_uint_32>(image.height), 8,
                   PNG_COLOR_TYPE_RGBA, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
      png_write_info(w.png, w.info);
      // PNG is top row first; the image's row 0 is the bottom.
      for (int y = image.height - 1; y >= 0; --y)
        png_write_row(w.png, image.rgba.data() + static_cast<std::size_t>(y) * image.width * 4);
      png_write_end(w.png, nullptr);
    }
    if (failed) throw std::runtime_error(file.string() + ": PNG encoding failed");
  }
  write_output(file, bytes);
}

void write_exr(const std::filesystem::path& file, const FloatImage& image) {
  StringOStream stream;
  try {
    Imf::Header header(image.width, image.height);
    for (const char* c : {"R", "G", "B", "A"}) header.channels().insert(c, Imf::Channel(Imf::FLOAT));
    if (!image.depth.empty()) header.channels().insert("Z", Imf::Channel(Imf::FLOAT));
    // EXR rows run top to bottom: point the frame buffer at the last row with a negative stride.
    const std::size_t w = static_cast<std::size_t>(image.width);
    const std::size_t last = static_cast<std::size_t>(image.height - 1) * w;
    const std::ptrdiff_t px = 4 * sizeof(float);
    const std::ptrdiff_t row = -static_cast<std::ptrdiff_t>(w) * px;
    Imf::FrameBuffer fb;
    const char* names[] = {"R", "G", "B", "A"};
    for (int c = 0; c < 4; ++c)
      fb.insert(names[c], Imf::Slice(Imf::FLOAT, (char*)(image.rgba.data() + last * 4 + c), px, row));
    if (!image.depth.empty())
      fb.insert("Z", Imf::Slice(Imf::FLOAT, (char*)(image.depth.data() + last), sizeof(float),
                                -static_cast<std::ptrdiff_t>(w) * static_cast<std::ptrdiff_t>(sizeof(float))));
    Imf::OutputFile out(stream, header);
    out.setFrameBuffer(fb);
    out.writePixels(image.height);
  } catch (const std::exception& e) {
    throw std::runtime_error(file.string() + ": EXR encoding failed: " + e.what());
  }
  write_output(file, stream.bytes());
}

Rgba8Image read_png(const std::filesystem::path& file) {
  PngReader r;
  r.fp = std::fopen(file.c_str(), "rb");
  if (!r.fp) throw std::runtime_error(file.string() + ": cannot open");
  unsigned char sig[8];
  if (std::fread(sig, 1, 8, r.fp) != 8 || png_sig_cmp(sig, 0, 8) != 0)
    throw std::runtime_error(file.string() + ": not a PNG file");
  r.png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  r.info = r.png ? png_create_info_struct(r.png) : nullptr;
  if (!r.png || !r.info) throw std::runtime_error(file.string() + ": libpng: out of memory");
  std::vector<png_bytep> rows;
  std::vector<uint8_t> top_first;
  if (setjmp(png_jmpbuf(r.png))) throw std::runtime_error(file.string() + ": libpng could not decode it");
  png_init_io(r.png, r.fp);
  png_set_sig_bytes(r.png, 8);
  png_read_info(r.png, r.info);
  png_uint_32 w = 0, h = 0;
  int bit_depth = 0, color_type = 0, interlace = 0;
  png_get_IHDR(r.png, r.info, &w, &h, &bit_depth, &color_type, &interlace, nullptr, nullptr);
  if (bit_depth != 8 || (color_type != PNG_COLOR_TYPE_RGBA && color_type != PNG_COLOR_TYPE_RGB) ||
      interlace != PNG_INTERLACE_NONE)
    throw std::runtime_error(file.string() + ": not a non-interlaced 8-bit RGB or RGBA PNG (bit depth " +
                             std::to_string(bit_depth) + ", colour type " + std::to_string(color_type) +
                             ", interlace " + std::to_string(interlace) + ")");
  if (color_type == PNG_COLOR_TYPE_RGB) {  // opaque: alpha 255 (a browser's screenshot)
    png_set_add_alpha(r.png, 0xff, PNG_FILLER_AFTER);
    png_read_update_info(r.png, r.info);
  }
  top_first.resize(static_cast<std::size_t>(w) * h * 4);
  for (png_uint_32 y = 0; y < h; ++y) rows.push_back(top_first.data() + static_cast<std::size_t>(y) * w * 4);
  png_read_image(r.png, rows.data());
  png_read_end(r.png, nullptr);
  Rgba8Image img{static_cast<int>(w), static_cast<int>(h), std::vector<uint8_t>(top_first.size())};
  for (png_uint_32 y = 0; y < h; ++y)  // PNG row y is image row h - 1 - y
    std::copy_n(rows[y], static_cast<std::size_t>(w) * 4, img.rgba.data() + static_cast<std::size_t>(h - 1 - y) * w * 4);
  return img;
}

FloatImage read_exr(const std::filesystem::path& file) {
  FloatImage img;
  try {
    Imf::InputFile in(file.c_str());
    const Imath::Box2i dw = in.header().dataWindow();
    img.width = dw.max.x - dw.min.x + 1;
    img.height = dw.max.y - dw.min.y + 1;
    const std::size_t w = static_cast<std::size_t>(img.width);
    img.rgba.assign(w * img.height * 4, 0.0f);
    const bool has_z = in.header().channels().findChannel("Z") != nullptr;
    if (has_z) img.depth.assign(w * img.height, 0.0f);
    // Row dw.min.y (the top) goes to image row height - 1: the base points at the last row, and
    // the y stride is negative, offset by the data window's origin.
    const std::ptrdiff_t px = 4 * sizeof(float), row = -static_cast<std::ptrdiff_t>(w) * px;
    const std::size_t last = static_cast<std::size_t>(img.height - 1) * w;
    auto base = [&](float* p, std::ptrdiff_t xs, std::ptrdiff_t ys) {
      return reinterpret_cast<char*>(p) - dw.min.x * xs - dw.min.y * ys;
    };
    Imf::FrameBuffer fb;
    const char* names[] = {"R", "G", "B", "A"};
    for (int c = 0; c < 4; ++c)
      fb.insert(names[c], Imf::Slice(Imf::FLOAT, base(img.rgba.data() + last * 4 + c, px, row), px, row));
    if (has_z) {
      const std::ptrdiff_t zrow = -static_cast<std::ptrdiff_t>(w * sizeof(float));
      fb.insert("Z", Imf::Slice(Imf::FLOAT, base(img.depth.data() + last, sizeof(float), zrow), sizeof(float), zrow));
    }
    in.setFrameBuffer(fb);
    in.readPixels(dw.min.y, dw.max.y);
  } catch (const std::exception& e) {
    throw std::runtime_error(file.string() + ": cannot read as OpenEXR: " + e.what());
  }
  return img;
}

}  // namespace fl::conformance
