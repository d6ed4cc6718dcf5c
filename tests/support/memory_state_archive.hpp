#pragma once
// A test double of the state archive (state/state_archive.hpp): entries kept in memory
// by their full path ("/model/fe/box/x_x"), written by one visit and read back by
// another. `skip` leaves entries out of both ways (their path contains one of the
// strings): the object keeps what it had, which is how a test proves that a piece of
// state matters. Bitwise comparison of two archives: same_bits().
#include <bit>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "state/state_archive.hpp"

namespace cosim::test {

class MemoryStateArchive : public state::StateArchive {
 public:
  void start_writing() { reading_ = false; }
  void start_reading() { reading_ = true; }
  std::vector<std::string> skip;

  bool reading() const override { return reading_; }
  void begin_group(std::string_view name) override { path_.push_back(std::string(name)); }
  void end_group() override { path_.pop_back(); }
  std::size_t size(std::string_view name, std::size_t current) override {
    const std::string key = path_of(name) + "#size";
    if (!reading_) {
      ints_[key] = {static_cast<std::int64_t>(current)};
      return current;
    }
    return static_cast<std::size_t>(ints_.at(key).at(0));
  }
  void doubles(std::string_view name, std::span<double> v) override { store(bits_, name, v); }
  void int64s(std::string_view name, std::span<std::int64_t> v) override { store(ints_, name, v); }
  void bytes(std::string_view name, std::span<unsigned char> v) override {
    std::vector<std::int64_t> wide(v.begin(), v.end());
    store(ints_, name, std::span<std::int64_t>(wide));
    if (reading_)
      for (std::size_t i = 0; i < v.size(); ++i) v[i] = static_cast<unsigned char>(wide[i]);
  }

  // The entries of `a` and `b` that differ in any bit ("" when none).
  static std::string first_difference(const MemoryStateArchive& a, const MemoryStateArchive& b) {
    for (const auto& [key, values] : a.bits_) {
      const auto it = b.bits_.find(key);
      if (it == b.bits_.end() || it->second != values) return key;
    }
    for (const auto& [key, values] : a.ints_) {
      const auto it = b.ints_.find(key);
      if (it == b.ints_.end() || it->second != values) return key;
    }
    if (a.bits_.size() != b.bits_.size() || a.ints_.size() != b.ints_.size()) return "(entry count)";
    return "";
  }
  std::size_t entries() const { return bits_.size() + ints_.size(); }

 private:
  std::string path_of(std::string_view name) const {
    std::string p;
    for (const std::string& g : path_) p += "/" + g;
    return p + "/" + std::string(name);
  }
  bool skipped(const std::string& key) const {
    for (const std::string& s : skip)
      if (key.find(s) != std::string::npos) return true;
    return false;
  }
  template <typename Map, typename T>
  void store(Map& map, std::string_view name, std::span<T> v) {
    const std::string key = path_of(name);
    if (skipped(key)) return;
    using Stored = typename Map::mapped_type::value_type;
    if (!reading_) {
      auto& out = map[key];
      out.clear();
      for (const T& x : v) out.push_back(std::bit_cast<Stored>(x));
      return;
    }
    const auto& in = map.at(key);
    if (in.size() != v.size()) throw state::StateArchiveError(key + ": stored length differs");
    for (std::size_t i = 0; i < v.size(); ++i) v[i] = std::bit_cast<T>(in[i]);
  }

  bool reading_ = false;
  std::vector<std::string> path_;
  std::map<std::string, std::vector<std::uint64_t>> bits_;
  std::map<std::string, std::vector<std::int64_t>> ints_;
};

}  // namespace cosim::test
