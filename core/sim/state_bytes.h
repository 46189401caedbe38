// \brief Raw little helpers to save and restore simulation state as bytes (checkpoints,
// core/io/checkpoint.h): trivially copyable values and vectors of them, full precision, in the
// machine's own byte order. Reading past the end throws StateFormatError.
#pragma once

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace bubblesim {

class StateFormatError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

namespace state_bytes {

template <typename T>
void put(std::vector<char>& out, const T& value) {
  static_assert(std::is_trivially_copyable_v<T>);
  const char* p = reinterpret_cast<const char*>(&value);
  out.insert(out.end(), p, p + sizeof(T));
}

template <typename T>
void putVector(std::vector<char>& out, const std::vector<T>& values) {
  static_assert(std::is_trivially_copyable_v<T>);
  put<std::uint64_t>(out, values.size());
  const char* p = reinterpret_cast<const char*>(values.data());
  out.insert(out.end(), p, p + values.size() * sizeof(T));
}

inline void putString(std::vector<char>& out, const std::string& s) {
  put<std::uint64_t>(out, s.size());
  out.insert(out.end(), s.begin(), s.end());
}

template <typename T>
T get(const char*& p, const char* end) {
  static_assert(std::is_trivially_copyable_v<T>);
  if (static_cast<std::size_t>(end - p) < sizeof(T)) throw StateFormatError("truncated state");
  T value;
  std::memcpy(&value, p, sizeof(T));
  p += sizeof(T);
  return value;
}

template <typename T>
void getVector(const char*& p, const char* end, std::vector<T>& values) {
  const auto n = get<std::uint64_t>(p, end);
  if (n > static_cast<std::uint64_t>(end - p) / sizeof(T))
    throw StateFormatError("truncated state");
  values.resize(static_cast<std::size_t>(n));
  std::memcpy(values.data(), p, values.size() * sizeof(T));
  p += values.size() * sizeof(T);
}

inline std::string getString(const char*& p, const char* end) {
  const auto n = get<std::uint64_t>(p, end);
  if (n > static_cast<std::uint64_t>(end - p)) throw StateFormatError("truncated state");
  std::string s(p, p + n);
  p += n;
  return s;
}

}  // namespace state_bytes
}  // namespace bubblesim
