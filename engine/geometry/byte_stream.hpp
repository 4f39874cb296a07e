#pragma once
// Plain values as bytes in the machine's own layout, to carry what a forked child read (a
// cluster template, a lab data set) back to its parent through a pipe: the same program on the
// same machine writes and reads them, so raw doubles are exact and need no portable format.
// The reader checks every size against the bytes left before it allocates, and calls `cut`
// (which must throw) on an answer cut short.
#include <cstdint>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

namespace bpmcal::engine {

struct ByteWriter {
  std::string out;
  void raw(const void* p, std::size_t n) { out.append(static_cast<const char*>(p), n); }
  void u64(std::uint64_t v) { raw(&v, sizeof v); }
  void num(double v) { raw(&v, sizeof v); }
  void str(const std::string& s) {
    u64(s.size());
    out += s;
  }
  template <class T>
  void vec(const std::vector<T>& v) {
    u64(v.size());
    if (!v.empty()) raw(v.data(), v.size() * sizeof(T));
  }
};

template <class Cut>
struct ByteReader {
  // A constructor, not an aggregate: clang before 17 deduces `Cut` from constructors only.
  ByteReader(const std::string& bytes, Cut on_cut) : in(bytes), cut(std::move(on_cut)) {}
  const std::string& in;
  Cut cut;  // throws
  std::size_t at = 0;
  void raw(void* p, std::size_t n) {
    if (in.size() - at < n) cut();
    std::memcpy(p, in.data() + at, n);
    at += n;
  }
  std::uint64_t u64() {
    std::uint64_t v = 0;
    raw(&v, sizeof v);
    return v;
  }
  double num() {
    double v = 0;
    raw(&v, sizeof v);
    return v;
  }
  // A count of items of `item` bytes each, no more than the bytes left could hold.
  std::size_t count(std::size_t item) {
    const std::uint64_t n = u64();
    if (n > (in.size() - at) / item) cut();
    return static_cast<std::size_t>(n);
  }
  std::string str() {
    const std::size_t n = count(1);
    std::string s = in.substr(at, n);
    at += n;
    return s;
  }
  template <class T>
  std::vector<T> vec() {
    std::vector<T> v(count(sizeof(T)));
    if (!v.empty()) raw(v.data(), v.size() * sizeof(T));
    return v;
  }
};

}  // namespace bpmcal::engine
