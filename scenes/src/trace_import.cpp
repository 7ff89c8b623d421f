// fixedlight import: an apitrace trace's GL calls into a ProgramStream, as a recording feeds it.
#include "fixedlight/scenes/trace_import.h"

#include <cstring>
#include <map>
#include <set>

#include "apitrace.h"
#include "call_table.h"
#include "fixedlight/scenes/parser.h"
#include "fixedlight/scenes/program_stream.h"

namespace fl::scenes {

namespace {

using apitrace::Value;
using detail::FnInfo;
using detail::Param;

constexpr uint32_t kGlutDoubleBit = 0x0002, kGlutDepthBit = 0x0010, kGlutStencilBit = 0x0020;

// GLX attribute keys (glx.h, glxext.h).
constexpr int64_t kGlxRgba = 4, kGlxDoublebuffer = 5, kGlxStereo = 6, kGlxUseGl = 1, kGlxDepthSize = 12,
                  kGlxStencilSize = 13, kGlxContextMajor = 0x2091, kGlxContextMinor = 0x2092,
                  kGlxContextProfileMask = 0x9126, kGlxFramebufferSrgb = 0x20B2;
constexpr int64_t kEglDepthSize = 0x3025, kEglStencilSize = 0x3026, kEglOpenglEsApi = 0x30A0,
                  kEglContextClientVersion = 0x3098, kEglRenderableType = 0x3040, kEglContextProfileMask = 0x30FD;

bool starts(const std::string& s, const char* p) { return s.rfind(p, 0) == 0; }

// Calls that only ask GL something, or make names: the program's GL answered them; a scene has
// no use for them.
bool is_query(const std::string& n) {
  if (starts(n, "glGet") || starts(n, "glIs")) return true;
  static const std::set<std::string> kQueries = {"glGenLists", "glGenTextures", "glReadPixels", "glAreTexturesResident",
                                                 "glFeedbackBuffer_unused"};
  return kQueries.count(n) != 0;
}

// A trace's attribute list (an ARRAY of key, value, ..., 0) as key/value pairs; for
// glXChooseVisual, keys that take no value get value 1.
std::map<int64_t, int64_t> attributes(const std::optional<Value>& list, bool choose_visual) {
  std::map<int64_t, int64_t> out;
  if (!list || list->type != Value::Type::Array) return out;
  const auto& v = list->items;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const int64_t key = v[i].as_integer();
    if (key == 0) break;
    if (choose_visual && (key == kGlxRgba || key == kGlxDoublebuffer || key == kGlxStereo || key == kGlxUseGl ||
                          key == kGlxFramebufferSrgb)) {
      out[key] = 1;
      continue;
    }
    if (i + 1 < v.size()) out[key] = v[++i].as_integer();
  }
  return out;
}

// An argument of a call as the program passed it, in the parameter type of the call table.
class Converter {
 public:
  // Throws StreamError for a value the call cannot take.
  ProgramArg convert(const apitrace::Call& call, const FnInfo& info, std::size_t i) {
    const std::optional<Value>& v = i < call.args.size() ? call.args[i] : std::nullopt;
    if (!v) throw StreamError("the trace holds no value for argument " + std::to_string(i + 1));
    const Param p = info.params[i].type;
    if (!detail::is_pointer(p)) {
      if (!v->is_number() && v->type != Value::Type::Null)
        throw StreamError("argument " + std::to_string(i + 1) + " is not a number in the trace");
      switch (p) {
        case Param::Float: case Param::ClampF: case Param::Double: case Param::ClampD: case Param::CDouble:
          return ProgramArg::r(v->as_double());
        default: return ProgramArg::i(v->as_integer());
      }
    }
    switch (v->type) {
      case Value::Type::Null: return ProgramArg::p(nullptr, 0);
      case Value::Type::Blob: return ProgramArg::p(v->blob->data(), v->blob->size(), v->blob);
      case Value::Type::Opaque:
        throw StreamError("argument " + std::to_string(i + 1) +
                          " is an offset into a buffer object (vertex and pixel buffer objects are not supported)");
      case Value::Type::Array: break;
      default: throw StreamError("argument " + std::to_string(i + 1) + " is not an array or blob in the trace");
    }
    // An array of values: packed in the pointee's own type.
    auto bytes = std::make_shared<std::vector<std::byte>>();
    const auto put = [&](auto x) {
      const std::size_t at = bytes->size();
      bytes->resize(at + sizeof x);
      std::memcpy(bytes->data() + at, &x, sizeof x);
    };
    for (const Value& e : v->items) {
      switch (p) {
        case Param::PtrFloat: put(static_cast<float>(e.as_double())); break;
        case Param::PtrDouble: put(e.as_double()); break;
        case Param::PtrInt: put(static_cast<int32_t>(e.as_integer())); break;
        case Param::PtrUInt: put(static_cast<uint32_t>(e.as_integer())); break;
        case Param::PtrUByte: put(static_cast<uint8_t>(e.as_integer())); break;
        default: throw StreamError("argument " + std::to_string(i + 1) + " is an array where the trace should hold a blob");
      }
    }
    return ProgramArg::p(bytes->data(), bytes->size(), bytes);
  }
};

}  // namespace

TraceImportResult import_trace(const std::filesystem::path& trace, const TraceImportOptions& options) {
  TraceImportResult result;
  try {
    apitrace::Reader reader(trace);
    StreamOptions so;
    so.first_frame = options.first_frame;
    so.last_frame = options.last_frame;
    std::string process = "an unnamed process";
    if (auto it = reader.properties().find("process.name"); it != reader.properties().end())
      process = std::filesystem::path(it->second).filename().string();
    ProgramStream stream(so);
    Converter converter;

    // The window: the drawable's size from apitrace's fake glViewport after the first
    // make-current; double buffering, depth and stencil from the config the program asked for.
    int width = 0, height = 0;
    uint32_t mode = 0;
    bool have_size = false;
    std::optional<uint32_t> gl_thread;
    std::map<std::string, uint64_t> unsupported;
    std::vector<std::string> unsupported_order;
    const auto count_unsupported = [&](const std::string& name) {
      if (unsupported[name]++ == 0) unsupported_order.push_back(name);
    };
    bool pending_flush = false;  // freeglut's glutSwapBuffers is glFlush then glXSwapBuffers
    int frames_seen = 0;
    // The program's window: the first config it chooses, the first context it makes current and
    // that call's drawable. GLUT's other windows (freeglut's menu windows have their own context,
    // whose glViewport the trace holds) are not the program's drawing: their calls are dropped,
    // and drawing in them is named as unsupported.
    bool have_mode = false;
    std::optional<int64_t> main_context, main_drawable;
    bool in_main_context = true;

    const auto feed = [&](Fn fn, std::span<const ProgramArg> args) {
      stream.call(fn, args);
    };
    const auto flush_pending = [&] {
      if (!pending_flush) return;
      pending_flush = false;
      feed(Fn::Flush, {});
    };

    apitrace::Call call;
    while (!stream.done() && reader.next(call)) {
      const std::string& n = call.name;
      const auto arg = [&](std::size_t i) -> const std::optional<Value>& {
        static const std::optional<Value> none;
        return i < call.args.size() ? call.args[i] : none;
      };
      // ---- the window system
      if (starts(n, "glX") || starts(n, "egl") || starts(n, "wgl") || starts(n, "CGL")) {
        if ((n == "glXChooseFBConfig" || n == "glXChooseVisual" || n == "eglChooseConfig") && !have_mode) {
          have_mode = true;
          const auto a = attributes(arg(n == "eglChooseConfig" ? 1 : 2), n == "glXChooseVisual");
          mode = n == "eglChooseConfig" ? kGlutDoubleBit : 0;
          if (auto it = a.find(kGlxDoublebuffer); n != "eglChooseConfig" && it != a.end() && it->second) mode |= kGlutDoubleBit;
          const int64_t depth_key = n == "eglChooseConfig" ? kEglDepthSize : kGlxDepthSize;
          const int64_t stencil_key = n == "eglChooseConfig" ? kEglStencilSize : kGlxStencilSize;
          if (auto it = a.find(depth_key); it != a.end() && it->second > 0) mode |= kGlutDepthBit;
          if (auto it = a.find(stencil_key); it != a.end() && it->second > 0) mode |= kGlutStencilBit;
          if (n == "eglChooseConfig")
            if (auto it = a.find(kEglRenderableType); it != a.end() && !(it->second & 0x0008))  // EGL_OPENGL_BIT
              throw StreamError("the trace is of an OpenGL ES program (eglChooseConfig without EGL_OPENGL_BIT); "
                                "fixedlight compares OpenGL 1.x");
        } else if (n == "glXCreateContextAttribsARB") {
          const auto a = attributes(arg(4), false);
          const int64_t major = a.count(kGlxContextMajor) ? a.at(kGlxContextMajor) : 1;
          const int64_t minor = a.count(kGlxContextMinor) ? a.at(kGlxContextMinor) : 0;
          const int64_t profile = a.count(kGlxContextProfileMask) ? a.at(kGlxContextProfileMask)
                                                                  : (major > 3 || (major == 3 && minor >= 2) ? 1 : 2);
          if (profile & 4) throw StreamError("the trace is of an OpenGL ES program; fixedlight compares OpenGL 1.x");
          if (profile & 1)
            throw StreamError("the trace is of a core-profile OpenGL " + std::to_string(major) + "." +
                              std::to_string(minor) + " program, which has no fixed-function pipeline");
        } else if (n == "eglBindAPI") {
          if (arg(0) && arg(0)->as_integer() == kEglOpenglEsApi)
            throw StreamError("the trace is of an OpenGL ES program (eglBindAPI(EGL_OPENGL_ES_API)); fixedlight "
                              "compares OpenGL 1.x");
        } else if (n == "eglCreateContext") {
          const auto a = attributes(arg(3), false);
          if (a.count(kEglContextProfileMask) && (a.at(kEglContextProfileMask) & 1))
            throw StreamError("the trace is of a core-profile OpenGL program, which has no fixed-function pipeline");
          (void)kEglContextClientVersion;
        } else if (n == "glXMakeCurrent" || n == "glXMakeContextCurrent" || n == "eglMakeCurrent" ||
                   n == "wglMakeCurrent") {
          // (dpy, drawable, ctx), (dpy, draw, read, ctx), (dpy, draw, read, ctx), (hdc, hglrc)
          const std::size_t ctx_arg = n == "glXMakeCurrent" ? 2 : n == "wglMakeCurrent" ? 1 : 3;
          const int64_t ctx = arg(ctx_arg) ? arg(ctx_arg)->as_integer() : 0;
          const int64_t drawable = arg(n == "wglMakeCurrent" ? 0 : 1) ? arg(n == "wglMakeCurrent" ? 0 : 1)->as_integer() : 0;
          if (!main_context && ctx != 0) {
            main_context = ctx;
            main_drawable = drawable;
          }
          in_main_context = !main_context || ctx == *main_context;
        } else if (n == "glXSwapBuffers" || n == "eglSwapBuffers" || n == "wglSwapBuffers") {
          const int64_t drawable = arg(n == "wglSwapBuffers" ? 0 : 1) ? arg(n == "wglSwapBuffers" ? 0 : 1)->as_integer() : 0;
          if (!main_drawable || drawable == *main_drawable) {
            pending_flush = false;  // freeglut's own flush before the swap: part of glutSwapBuffers
            feed(Fn::glutSwapBuffers, {});
            ++frames_seen;
          }
        }
        continue;
      }
      if (!starts(n, "gl")) {
        if (n == "memcpy" && call.fake) count_unsupported("glMapBuffer (memory written through a mapped buffer)");
        continue;  // the tracer's own bookkeeping
      }
      if (!gl_thread) gl_thread = call.thread;
      if (call.thread != *gl_thread)
        throw StreamError("the trace makes GL calls from more than one thread (call " + std::to_string(call.no) + ")");
      if (!in_main_context) {
        if (n == "glBegin" || (starts(n, "glDraw") && !starts(n, "glDrawBuffer")) || n == "glClear" || n == "glCallList" || n == "glCallLists" ||
            starts(n, "glRect") || n == "glArrayElement")
          count_unsupported("drawing in a second GL context (another window)");
        continue;
      }
      // ---- apitrace's own calls: the drawable's size
      if (call.fake && (n == "glViewport" || n == "glScissor")) {
        if (n == "glViewport" && !have_size && arg(2) && arg(3)) {
          width = static_cast<int>(arg(2)->as_integer());
          height = static_cast<int>(arg(3)->as_integer());
          have_size = true;
        }
        continue;
      }
      if (is_query(n)) continue;
      // ---- frames: a glFlush is held back one call, in case the swap follows
      if (n == "glFlush") {
        flush_pending();
        pending_flush = true;
        continue;
      }
      flush_pending();
      try {
        // ---- display lists
        if (n == "glNewList") {
          stream.new_list(static_cast<uint32_t>(arg(0)->as_integer()), static_cast<uint32_t>(arg(1)->as_integer()));
          continue;
        }
        if (n == "glEndList") { stream.end_list(); continue; }
        if (n == "glCallList") { stream.call_list(static_cast<uint32_t>(arg(0)->as_integer())); continue; }
        if (n == "glListBase") { stream.list_base(static_cast<uint32_t>(arg(0)->as_integer())); continue; }
        if (n == "glDeleteLists") {
          stream.delete_lists(static_cast<uint32_t>(arg(0)->as_integer()), arg(1)->as_integer());
          continue;
        }
        if (n == "glCallLists") {
          const std::optional<Value>& lists = arg(2);
          if (lists && lists->type == Value::Type::Blob)
            stream.call_lists(arg(0)->as_integer(), static_cast<uint32_t>(arg(1)->as_integer()),
                              {lists->blob->data(), lists->blob->size(), lists->blob});
          else
            count_unsupported("glCallLists (names not in a blob)");
          continue;
        }
        const FnInfo* info = detail::find_call(n);
        if (!info || (info->flags & (detail::kGlutInit | detail::kGlutShape)) || info->fn == Fn::glutSwapBuffers) {
          count_unsupported(n);
          continue;
        }
        std::vector<ProgramArg> args;
        for (std::size_t i = 0; i < info->argc; ++i) args.push_back(converter.convert(call, *info, i));
        feed(info->fn, args);
      } catch (const StreamError& e) {
        throw StreamError("call " + std::to_string(call.no) + " " + n + ": " + e.what());
      }
    }
    if (!stream.done()) flush_pending();
    if (!unsupported_order.empty()) {
      result.message = trace.string() + ": the trace calls what fixedlight does not support:";
      for (const std::string& name : unsupported_order)
        result.message += "\n  " + unsupported_call_message(name) + " (" + std::to_string(unsupported[name]) +
                          (unsupported[name] == 1 ? " call)" : " calls)");
      return result;
    }
    if (!have_size)
      throw StreamError("the trace records no drawable size (apitrace's fake glViewport after the context was made "
                        "current): is it a trace of an OpenGL program?");
    if (options.first_frame > 0 && stream.frames_ended() <= options.first_frame)
      throw StreamError("--frames: the trace has " + std::to_string(stream.frames_ended()) + " frames, fewer than " +
                        std::to_string(options.first_frame + 1));
    stream.window(width, height, mode);
    const int last = options.last_frame >= 0 ? std::min(options.last_frame, stream.frames_ended())
                                             : stream.frames_ended();
    (void)frames_seen;
    std::string header = "Imported by fixedlight import from " + trace.filename().string() + " (apitrace trace version " +
                         std::to_string(reader.version()) + ", process " + process + "): frames " +
                         std::to_string(options.first_frame) + " to " + std::to_string(std::max(last - 1, 0)) + ".\n" +
                         "What GL saw: the program's GL calls with the values the trace holds (floats as stored, not as\n"
                         "apitrace dump prints them), display lists written where they are called, client arrays copied\n"
                         "from the trace's blobs when a draw reads them; GLX/EGL calls, queries and apitrace's fake\n"
                         "glViewport/glScissor dropped; a frame ends at each swap (the glFlush freeglut makes before it\n"
                         "is part of the swap).";
    stream.set_header(header);
    result.scene_text = stream.finish();
    result.frames = stream.frames_ended() - options.first_frame;
    (void)parse_scene(result.scene_text, trace.string());
    result.ok = true;
  } catch (const apitrace::TraceError& e) {
    result.message = e.what();
  } catch (const StreamError& e) {
    result.message = trace.string() + ": " + e.what();
  } catch (const ParseError& e) {
    result.message = trace.string() + ": the trace draws with what the scene language cannot take: " + e.what();
  }
  return result;
}

}  // namespace fl::scenes
