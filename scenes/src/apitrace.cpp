#include "apitrace.h"

#include <snappy-c.h>
#include <zlib.h>

#include <cstdio>
#include <cstring>
#include <fstream>

namespace fl::scenes::apitrace {

namespace {

constexpr std::size_t kMaxChunk = std::size_t{64} << 20;      // a chunk's compressed or uncompressed size
constexpr std::size_t kMaxString = std::size_t{256} << 20;    // a string or blob
constexpr std::size_t kMaxItems = std::size_t{64} << 20;      // an array's or signature's elements
constexpr int kMaxDepth = 64;                                 // values nested in values

}  // namespace

int64_t Value::as_integer() const {
  switch (type) {
    case Type::True: return 1;
    case Type::Float: case Type::Double: return static_cast<int64_t>(real);
    default: return integer;
  }
}

double Value::as_double() const {
  switch (type) {
    case Type::Float: case Type::Double: return real;
    case Type::UInt: case Type::Bitmask: case Type::Opaque: return static_cast<double>(static_cast<uint64_t>(integer));
    case Type::True: return 1.0;
    default: return static_cast<double>(integer);
  }
}

// The uncompressed stream, from either container.
struct Reader::Source {
  std::ifstream file;
  gzFile gz = nullptr;
  bool snappy = false;
  std::vector<char> chunk;
  std::size_t at = 0;       // in chunk
  uint64_t offset = 0;      // stream bytes consumed
  uint64_t file_offset = 2;
  std::string error;        // a container error, reported by the reader

  ~Source() {
    if (gz) gzclose(gz);
  }

  // Refills the chunk; false at the end of the data (or on error, with `error` set).
  bool refill() {
    if (!snappy) {
      chunk.resize(1 << 16);
      const int k = gzread(gz, chunk.data(), static_cast<unsigned>(chunk.size()));
      if (k < 0) {
        int code = 0;
        error = std::string("gzip data is corrupt: ") + gzerror(gz, &code);
        return false;
      }
      chunk.resize(static_cast<std::size_t>(k));
      at = 0;
      return k > 0;
    }
    unsigned char len[4];
    file.read(reinterpret_cast<char*>(len), 4);
    if (file.gcount() == 0) return false;  // the end of the file, at a chunk boundary
    if (file.gcount() != 4) {
      error = "the file ends inside a chunk's length (byte " + std::to_string(file_offset) + ")";
      return false;
    }
    const std::size_t compressed = len[0] | (len[1] << 8) | (len[2] << 16) | (std::size_t{len[3]} << 24);
    if (compressed == 0) return false;
    if (compressed > kMaxChunk) {
      error = "a chunk of " + std::to_string(compressed) + " bytes at byte " + std::to_string(file_offset) +
              " is not a Snappy chunk apitrace writes (the file is corrupt)";
      return false;
    }
    std::vector<char> in(compressed);
    file.read(in.data(), static_cast<std::streamsize>(compressed));
    if (static_cast<std::size_t>(file.gcount()) != compressed) {
      error = "the file ends inside the chunk at byte " + std::to_string(file_offset) + " (" +
              std::to_string(file.gcount()) + " of its " + std::to_string(compressed) + " bytes): it is truncated";
      return false;
    }
    size_t out_len = 0;
    if (snappy_uncompressed_length(in.data(), compressed, &out_len) != SNAPPY_OK || out_len > kMaxChunk) {
      error = "the chunk at byte " + std::to_string(file_offset) + " is not valid Snappy data (the file is corrupt)";
      return false;
    }
    chunk.resize(out_len);
    if (snappy_uncompress(in.data(), compressed, chunk.data(), &out_len) != SNAPPY_OK) {
      error = "the chunk at byte " + std::to_string(file_offset) + " is not valid Snappy data (the file is corrupt)";
      return false;
    }
    chunk.resize(out_len);
    file_offset += 4 + compressed;
    at = 0;
    return true;
  }

  int get() {
    while (at >= chunk.size())
      if (!refill()) return -1;
    ++offset;
    return static_cast<unsigned char>(chunk[at++]);
  }

  bool read(void* out, std::size_t n) {
    auto* p = static_cast<char*>(out);
    while (n > 0) {
      if (at >= chunk.size() && !refill()) return false;
      const std::size_t k = std::min(n, chunk.size() - at);
      std::memcpy(p, chunk.data() + at, k);
      at += k;
      p += k;
      n -= k;
      offset += k;
    }
    return true;
  }
};

Reader::Reader(const std::filesystem::path& trace) : source_(std::make_unique<Source>()), path_(trace) {
  Source& s = *source_;
  s.file.open(trace, std::ios::binary);
  if (!s.file) throw TraceError(trace.string() + ": cannot open the trace");
  unsigned char magic[2] = {0, 0};
  s.file.read(reinterpret_cast<char*>(magic), 2);
  if (s.file.gcount() != 2) throw TraceError(trace.string() + ": not an apitrace trace (the file is too short)");
  if (magic[0] == 'a' && magic[1] == 't') {
    s.snappy = true;
  } else if (magic[0] == 0x1f && magic[1] == 0x8b) {
    s.file.close();
    s.gz = gzopen(trace.c_str(), "rb");
    if (!s.gz) throw TraceError(trace.string() + ": cannot open the gzip trace");
  } else {
    throw TraceError(trace.string() +
                     ": not an apitrace trace this reader knows (no Snappy 'at' or gzip magic; a Brotli trace can be "
                     "converted with `apitrace repack`, which writes Snappy)");
  }
  version_ = uint("the version");
  if (version_ > 6) fail("trace format version " + std::to_string(version_) + " is newer than the 6 this reader knows");
  semantic_ = version_;
  if (version_ >= 6) {
    semantic_ = uint("the semantic version");
    for (int k = 0; k < 1024; ++k) {
      std::string name = string("a property name");
      if (name.empty()) break;
      properties_[name] = string("a property value");
    }
  }
}

Reader::~Reader() = default;

void Reader::fail(const std::string& message) const {
  std::string where = path_.string() + ": " + message + " (stream byte " + std::to_string(source_->offset);
  if (current_) where += ", in call " + std::to_string(current_->no) + " " + current_->name;
  throw TraceError(where + ")");
}

int Reader::byte() { return source_->get(); }

template <class Map>
Map& Reader::signature_slot(Map& signatures) {
  // Each signature is written once and then referred to by its number; a program has some
  // thousands. Past the limit the stream is not a program's (each new one would stay in memory).
  if (signatures.size() >= kMaxSignatures)
    fail("more than " + std::to_string(kMaxSignatures) + " signatures of one kind: not a trace a program writes");
  return signatures;
}

int Reader::need_byte(const char* what) {
  const int b = source_->get();
  if (b < 0) fail(source_->error.empty() ? std::string("the trace ends inside ") + what + ": it is truncated"
                                         : source_->error);
  return b;
}

uint64_t Reader::uint(const char* what) {
  uint64_t v = 0;
  for (int shift = 0; shift < 70; shift += 7) {
    const int b = need_byte(what);
    if (shift == 63 && (b & 0x7e)) fail(std::string("an integer too large for 64 bits in ") + what);
    v |= uint64_t(b & 0x7f) << shift;
    if (!(b & 0x80)) return v;
  }
  fail(std::string("an integer longer than 10 bytes in ") + what);
}

int64_t Reader::sint(const char* what) {
  const int tag = need_byte(what);
  const uint64_t u = uint(what);
  if (tag == 0x03) return -static_cast<int64_t>(u);
  if (tag == 0x04) return static_cast<int64_t>(u);
  fail(std::string("a signed integer with tag ") + std::to_string(tag) + " in " + what);
}

std::string Reader::string(const char* what) {
  const uint64_t n = uint(what);
  if (n > kMaxString) fail(std::string("a string of ") + std::to_string(n) + " bytes in " + what);
  std::string s(static_cast<std::size_t>(n), '\0');
  if (n && !source_->read(s.data(), s.size()))
    fail(source_->error.empty() ? std::string("the trace ends inside ") + what + ": it is truncated" : source_->error);
  return s;
}

Value Reader::value(int depth) {
  if (depth > kMaxDepth) fail("values nested more than 64 deep");
  Value v;
  const int code = need_byte("a value");
  switch (code) {
    case 0x00: v.type = Value::Type::Null; break;
    case 0x01: v.type = Value::Type::False; break;
    case 0x02: v.type = Value::Type::True; v.integer = 1; break;
    case 0x03: v.type = Value::Type::SInt; v.integer = -static_cast<int64_t>(uint("a signed integer")); break;
    case 0x04: v.type = Value::Type::UInt; v.integer = static_cast<int64_t>(uint("an unsigned integer")); break;
    case 0x05: {
      float f;
      if (!source_->read(&f, 4)) fail("the trace ends inside a float: it is truncated");
      v.type = Value::Type::Float;
      v.real = f;
      break;
    }
    case 0x06: {
      double d;
      if (!source_->read(&d, 8)) fail("the trace ends inside a double: it is truncated");
      v.type = Value::Type::Double;
      v.real = d;
      break;
    }
    case 0x07: v.type = Value::Type::String; v.text = string("a string"); break;
    case 0x08: {
      const uint64_t n = uint("a blob's size");
      if (n > kMaxString) fail("a blob of " + std::to_string(n) + " bytes");
      auto blob = std::make_shared<std::vector<std::byte>>(static_cast<std::size_t>(n));
      if (n && !source_->read(blob->data(), blob->size())) fail("the trace ends inside a blob: it is truncated");
      v.type = Value::Type::Blob;
      v.blob = std::move(blob);
      break;
    }
    case 0x09: {
      v.type = Value::Type::Enum;
      const uint64_t id = uint("an enum signature");
      if (version_ >= 3) {
        auto it = enums_.find(id);
        if (it == enums_.end()) {
          EnumSig sig;
          const uint64_t n = uint("an enum signature's size");
          if (n > kMaxItems) fail("an enum signature of " + std::to_string(n) + " values");
          for (uint64_t k = 0; k < n; ++k) {
            std::string name = string("an enum name");
            sig.values.emplace_back(std::move(name), sint("an enum value"));
          }
          it = signature_slot(enums_).emplace(id, std::move(sig)).first;
        }
        v.integer = sint("an enum value");
        for (const auto& [name, value] : it->second.values)
          if (value == v.integer) {
            v.text = name;
            break;
          }
      } else {
        auto it = enums_.find(id);
        if (it == enums_.end()) {
          EnumSig sig;
          std::string name = string("an enum name");
          sig.values.emplace_back(std::move(name), sint("an enum value"));
          it = signature_slot(enums_).emplace(id, std::move(sig)).first;
        }
        v.text = it->second.values[0].first;
        v.integer = it->second.values[0].second;
      }
      break;
    }
    case 0x0a: {
      v.type = Value::Type::Bitmask;
      const uint64_t id = uint("a bitmask signature");
      if (!bitmasks_.count(id)) {
        BitmaskSig sig;
        const uint64_t n = uint("a bitmask signature's size");
        if (n > kMaxItems) fail("a bitmask signature of " + std::to_string(n) + " flags");
        for (uint64_t k = 0; k < n; ++k) {
          std::string name = string("a bitmask flag");
          sig.flags.emplace_back(std::move(name), uint("a bitmask flag's value"));
        }
        signature_slot(bitmasks_).emplace(id, std::move(sig));
      }
      v.integer = static_cast<int64_t>(uint("a bitmask value"));
      break;
    }
    case 0x0b: {
      v.type = Value::Type::Array;
      const uint64_t n = uint("an array's length");
      if (n > kMaxItems) fail("an array of " + std::to_string(n) + " elements");
      v.items.reserve(static_cast<std::size_t>(std::min<uint64_t>(n, 1 << 16)));
      for (uint64_t k = 0; k < n; ++k) v.items.push_back(value(depth + 1));
      break;
    }
    case 0x0c: {
      v.type = Value::Type::Struct;
      const uint64_t id = uint("a struct signature");
      auto it = structs_.find(id);
      if (it == structs_.end()) {
        StructSig sig;
        sig.name = string("a struct name");
        const uint64_t n = uint("a struct signature's size");
        if (n > 4096) fail("a struct of " + std::to_string(n) + " members");
        for (uint64_t k = 0; k < n; ++k) sig.members.push_back(string("a struct member name"));
        it = signature_slot(structs_).emplace(id, std::move(sig)).first;
      }
      v.text = it->second.name;
      const std::size_t members = it->second.members.size();
      for (std::size_t k = 0; k < members; ++k) v.items.push_back(value(depth + 1));
      break;
    }
    case 0x0d: v.type = Value::Type::Opaque; v.integer = static_cast<int64_t>(uint("a pointer")); break;
    case 0x0e:
      v.type = Value::Type::Repr;
      v.items.push_back(value(depth + 1));
      v.items.push_back(value(depth + 1));
      break;
    case 0x0f: {
      v.type = Value::Type::WString;
      const uint64_t n = uint("a wide string's length");
      if (n > kMaxString) fail("a wide string of " + std::to_string(n) + " characters");
      for (uint64_t k = 0; k < n; ++k) {
        const uint64_t c = uint("a wide character");
        v.text.push_back(c < 0x80 ? static_cast<char>(c) : '?');
      }
      break;
    }
    default: fail("an unknown value type " + std::to_string(code) + " (the trace is corrupt)");
  }
  return v;
}

void Reader::details(Call& call, bool enter) {
  for (;;) {
    const int d = need_byte("a call's details");
    switch (d) {
      case 0x00: return;
      case 0x01: {
        const uint64_t index = uint("an argument index");
        if (index > 64) fail("argument index " + std::to_string(index));
        if (call.args.size() <= index) call.args.resize(static_cast<std::size_t>(index) + 1);
        call.args[static_cast<std::size_t>(index)] = value(0);
        break;
      }
      case 0x02: call.ret = value(0); break;
      case 0x04: {
        if (!enter) fail("a backtrace in a call's return");
        const uint64_t n = uint("a backtrace's length");
        if (n > 4096) fail("a backtrace of " + std::to_string(n) + " frames");
        for (uint64_t k = 0; k < n; ++k) {
          const uint64_t id = uint("a backtrace frame");
          if (frames_.count(id)) continue;
          frames_[id] = true;
          for (;;) {
            const int f = need_byte("a backtrace frame");
            if (f == 0) break;
            if (f >= 1 && f <= 3) (void)string("a backtrace frame");
            else if (f == 4 || f == 5) (void)uint("a backtrace frame");
            else fail("an unknown backtrace detail " + std::to_string(f));
          }
        }
        break;
      }
      case 0x05: call.fake = (uint("call flags") & 1) != 0; break;
      default: fail("an unknown call detail " + std::to_string(d) + " (the trace is corrupt)");
    }
  }
}

bool Reader::next(Call& out) {
  for (;;) {
    current_ = nullptr;
    const int event = byte();
    if (event < 0) {
      if (!source_->error.empty()) fail(source_->error);
      if (!pending_.empty()) {
        const Call& c = pending_.begin()->second;
        throw TraceError(path_.string() + ": the trace ends inside call " + std::to_string(c.no) + " " + c.name +
                         ", which never returned: the program was stopped while tracing (the trace is truncated)");
      }
      return false;
    }
    if (event == 0x00) {
      // A program's trace has a call or two in flight per thread (entered, not yet left); a stream
      // that only enters calls (a gzip of zeros is 4 bytes a call) would keep every one in memory.
      if (pending_.size() >= kMaxCallsInFlight)
        fail("more than " + std::to_string(kMaxCallsInFlight) +
             " calls entered and not left: not a trace a program writes (the trace is corrupt)");
      Call c;
      c.no = next_call_++;
      if (version_ >= 4) c.thread = static_cast<uint32_t>(uint("a thread number"));
      const uint64_t id = uint("a function signature");
      auto it = functions_.find(id);
      if (it == functions_.end()) {
        FunctionSig sig;
        sig.name = string("a function name");
        const uint64_t n = uint("a function's argument count");
        if (n > 64) fail("a function with " + std::to_string(n) + " arguments");
        for (uint64_t k = 0; k < n; ++k) sig.arg_names.push_back(string("an argument name"));
        it = signature_slot(functions_).emplace(id, std::move(sig)).first;
      }
      c.name = it->second.name;
      c.arg_names = it->second.arg_names;
      c.args.resize(c.arg_names.size());
      auto [slot, fresh] = pending_.emplace(c.no, std::move(c));
      current_ = &slot->second;
      details(slot->second, true);
      continue;
    }
    if (event == 0x01) {
      const uint64_t no = uint("a call number");
      auto it = pending_.find(no);
      if (it == pending_.end()) {
        Call ignored;
        ignored.no = no;
        details(ignored, false);
        continue;
      }
      current_ = &it->second;
      details(it->second, false);
      out = std::move(it->second);
      pending_.erase(it);
      current_ = nullptr;
      return true;
    }
    fail("an unknown event " + std::to_string(event) + " (the trace is corrupt)");
  }
}

}  // namespace fl::scenes::apitrace
