// apitrace's binary trace format (trace versions 0 to 6, as apitrace 11 writes and reads them),
// read natively so that every float and blob is exactly what the program passed. Written from the
// format's description (apitrace's docs/FORMAT.markdown and the behaviour of its parser, learned,
// not copied):
//  * container: 'a' 't' then chunks of {uint32 little-endian length, raw Snappy block}; gzip
//    (apitrace repack -z) is read too; Brotli (repack -b) is refused with a message;
//  * stream: unsigned LEB128 integers, length-prefixed strings, host-order floats; a header
//    (version, semantic version and properties from version 6); events ENTER (thread, function
//    signature, details) and LEAVE (call number, details); signatures defined inline at their
//    first use, by id, in five separate id spaces; typed values.
// Calls come out when their LEAVE is read (apitrace's completion order).
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace fl::scenes::apitrace {

class TraceError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Value {
  enum class Type : uint8_t { Null, False, True, SInt, UInt, Float, Double, String, Blob, Enum, Bitmask, Array, Struct,
                              Opaque, Repr, WString };
  Type type = Type::Null;
  int64_t integer = 0;  // SInt, UInt, Enum, Bitmask, Opaque (as the bits)
  double real = 0.0;    // Float (widened exactly), Double
  std::string text;     // String; Enum: the value's first name in its signature, when it has one
  std::shared_ptr<const std::vector<std::byte>> blob;
  std::vector<Value> items;  // Array elements, Struct members, Repr (human, machine)

  bool is_number() const {
    return type == Type::SInt || type == Type::UInt || type == Type::Enum || type == Type::Bitmask ||
           type == Type::Float || type == Type::Double || type == Type::False || type == Type::True;
  }
  // The value as an integer (booleans 0/1, floats truncated) or as a double.
  int64_t as_integer() const;
  double as_double() const;
};

struct Call {
  uint64_t no = 0;
  uint32_t thread = 0;
  std::string name;
  std::vector<std::string> arg_names;
  std::vector<std::optional<Value>> args;  // by index; unset when the trace wrote none
  std::optional<Value> ret;
  bool fake = false;
};

class Reader {
 public:
  explicit Reader(const std::filesystem::path& trace);
  ~Reader();
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  uint64_t version() const { return version_; }
  const std::map<std::string, std::string>& properties() const { return properties_; }

  // The next completed call; false at the end of the trace. Throws TraceError for a truncated or
  // corrupt trace, naming the position (and the call, when inside one).
  bool next(Call& out);

 private:
  struct Source;
  struct FunctionSig {
    std::string name;
    std::vector<std::string> arg_names;
  };
  struct EnumSig {
    std::vector<std::pair<std::string, int64_t>> values;
  };
  struct BitmaskSig {
    std::vector<std::pair<std::string, uint64_t>> flags;
  };
  struct StructSig {
    std::string name;
    std::vector<std::string> members;
  };

  int byte();          // -1 at the end of the stream
  int need_byte(const char* what);
  uint64_t uint(const char* what);
  int64_t sint(const char* what);  // a tagged SINT/UINT (enum values)
  std::string string(const char* what);
  Value value(int depth);
  void details(Call& call, bool enter);
  [[noreturn]] void fail(const std::string& message) const;

  std::unique_ptr<Source> source_;
  std::filesystem::path path_;
  uint64_t version_ = 0, semantic_ = 0;
  std::map<std::string, std::string> properties_;
  std::map<uint64_t, FunctionSig> functions_;
  std::map<uint64_t, EnumSig> enums_;
  std::map<uint64_t, BitmaskSig> bitmasks_;
  std::map<uint64_t, StructSig> structs_;
  std::map<uint64_t, bool> frames_;  // backtrace frames: only their ids matter
  std::map<uint64_t, Call> pending_;
  static constexpr std::size_t kMaxCallsInFlight = 4096;
  static constexpr std::size_t kMaxSignatures = std::size_t{1} << 20;
  template <class Map>
  Map& signature_slot(Map& signatures);
  uint64_t next_call_ = 0;
  const Call* current_ = nullptr;  // for messages
};

}  // namespace fl::scenes::apitrace
