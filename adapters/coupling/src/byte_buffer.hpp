#pragma once
// Writer/Reader of the protocol's byte buffers: fixed-width little-endian scalars (the machines of
// one job share a byte order; the magic catches a mismatch), length-prefixed strings and arrays.
// The Reader never reads past the end: a short buffer is a ProtocolError naming the field.

#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <vector>

#include "wavestrike/coupling/protocol.hpp"

namespace wavestrike::coupling::detail {

class Writer {
 public:
  template <typename T>
  void put(T v) {
    static_assert(std::is_trivially_copyable_v<T>);
    append(&v, sizeof(T));
  }
  void put_string(const std::string& s) {
    put<std::uint64_t>(s.size());
    append(s.data(), s.size());
  }
  template <typename T>
  void put_array(const std::vector<T>& v) {
    put<std::uint64_t>(v.size());
    append(v.data(), v.size() * sizeof(T));
  }
  Bytes take() { return std::move(bytes_); }

 private:
  // resize + memcpy rather than vector::insert: GCC 12 -O3 warns falsely (-Wstringop-overflow) on the latter.
  void append(const void* p, std::size_t n) {
    if (n == 0) return;
    const std::size_t at = bytes_.size();
    bytes_.resize(at + n);
    std::memcpy(bytes_.data() + at, p, n);
  }
  Bytes bytes_;
};

class Reader {
 public:
  explicit Reader(std::span<const std::byte> bytes, const char* message) : bytes_(bytes), message_(message) {}
  template <typename T>
  T get(const char* field) {
    need(sizeof(T), field);
    T v;
    std::memcpy(&v, bytes_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  std::string get_string(const char* field) {
    const auto n = get<std::uint64_t>(field);
    need(n, field);
    std::string s(reinterpret_cast<const char*>(bytes_.data() + pos_), n);
    pos_ += n;
    return s;
  }
  template <typename T>
  std::vector<T> get_array(const char* field) {
    const auto n = get<std::uint64_t>(field);
    if (n > bytes_.size() / sizeof(T)) short_buffer(field);
    need(n * sizeof(T), field);
    std::vector<T> v(n);
    if (n) std::memcpy(v.data(), bytes_.data() + pos_, n * sizeof(T));
    pos_ += n * sizeof(T);
    return v;
  }
  /// A message must be consumed exactly: trailing bytes mean the two sides disagree on the format.
  void finish() const;

 private:
  void need(std::uint64_t n, const char* field) const {
    if (n > bytes_.size() - pos_) short_buffer(field);
  }
  [[noreturn]] void short_buffer(const char* field) const;
  std::span<const std::byte> bytes_;
  const char* message_;
  std::size_t pos_ = 0;
};

}  // namespace wavestrike::coupling::detail
