#pragma once
// One definition per piece of run state, for saving and restoring it (the state's
// counterpart of the scene layer's visit/archive pair, after Drake's
// `Serialize(Archive*)`): every stateful class has ONE
//   void visit_state(StateArchive& archive);
// that names each member it carries from one step to the next. A writing archive
// only reads the members; a reading archive overwrites them with the stored values.
// Values are stored as they are (doubles bit for bit), so a restored object steps on
// exactly as the one that was saved.
//
// This header knows nothing of files: the io layer (src/io/checkpoint.hpp) implements
// the archive on HDF5, one group per object. It sits below fe/, rigid/ and coupling/
// (a header-only library) so that each engine layer can describe its own state.
//
// Lengths that are part of the state (the active contacts of the last step) go through
// size(): the writer records the current length and returns it, the reader returns the
// stored length; the caller resizes before visiting the arrays. Every other array is
// sized by the model, and a reader refuses a stored array of another length
// (StateArchiveError naming the entry).
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace cosim::state {

// A stored state that does not fit the object it is restored into (a missing entry, an
// array of another length); what() names the entry ("/fe/finger_A/x").
class StateArchiveError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class StateArchive {
 public:
  virtual ~StateArchive() = default;

  // True for a reading (restoring) archive.
  virtual bool reading() const = 0;
  // Nested groups, one per object ("fe" / "finger_A"); names are non-empty without '/'.
  virtual void begin_group(std::string_view name) = 0;
  virtual void end_group() = 0;
  // A length that is part of the state (see above).
  virtual std::size_t size(std::string_view name, std::size_t current) = 0;
  virtual void doubles(std::string_view name, std::span<double> values) = 0;
  virtual void int64s(std::string_view name, std::span<std::int64_t> values) = 0;
  virtual void bytes(std::string_view name, std::span<unsigned char> values) = 0;

  // ---- conveniences on top of the primitives --------------------------------------
  void value(std::string_view name, double& v) { doubles(name, {&v, 1}); }
  void value(std::string_view name, std::int64_t& v) { int64s(name, {&v, 1}); }
  // Other integers and bool: stored as int64 (lossless).
  template <typename Int>
  requires(std::is_integral_v<Int> && !std::is_same_v<Int, std::int64_t>) void value(std::string_view name, Int& v) {
    std::int64_t wide = static_cast<std::int64_t>(v);
    int64s(name, {&wide, 1});
    if (reading()) v = static_cast<Int>(wide);
  }
  // A fixed-size block of doubles: an Eigen fixed matrix or vector, std::array<double, N>.
  template <typename Dense>
  requires requires(Dense& d) {
    { d.data() } -> std::convertible_to<double*>;
    d.size();
  }
  void dense(std::string_view name, Dense& d) {
    doubles(name, std::span<double>(d.data(), static_cast<std::size_t>(d.size())));
  }
  void vector(std::string_view name, std::vector<double>& v) { doubles(name, v); }
  void vector(std::string_view name, std::vector<unsigned char>& v) { bytes(name, v); }
  // Three components of structure-of-arrays node data (x_[0], x_[1], x_[2]).
  void components(std::string_view name, std::array<std::vector<double>, 3>& soa) {
    static constexpr std::string_view suffix[3] = {"_x", "_y", "_z"};
    for (int c = 0; c < 3; ++c) doubles(std::string(name) + std::string(suffix[c]), soa[static_cast<std::size_t>(c)]);
  }
};

// RAII group: begin_group on construction, end_group on destruction.
class StateGroup {
 public:
  StateGroup(StateArchive& archive, std::string_view name) : archive_(archive) { archive_.begin_group(name); }
  ~StateGroup() { archive_.end_group(); }
  StateGroup(const StateGroup&) = delete;
  StateGroup& operator=(const StateGroup&) = delete;

 private:
  StateArchive& archive_;
};

// One member of every element of a vector of structs, stored as one array (structure
// of arrays in the file): a double, an integer or bool, a fixed-size Eigen vector, or
// a std::array of integers. The vector's length must already be right (see size()).
// Adding a member to a struct's state is one line of these.
template <typename T, typename Member>
void member_array(StateArchive& archive, std::string_view name, std::vector<T>& items, Member T::*member) {
  const std::size_t n = items.size();
  if constexpr (std::is_same_v<Member, double>) {
    std::vector<double> column(n);
    for (std::size_t i = 0; i < n; ++i) column[i] = items[i].*member;
    archive.doubles(name, column);
    if (archive.reading())
      for (std::size_t i = 0; i < n; ++i) items[i].*member = column[i];
  } else if constexpr (std::is_integral_v<Member>) {
    std::vector<std::int64_t> column(n);
    for (std::size_t i = 0; i < n; ++i) column[i] = static_cast<std::int64_t>(items[i].*member);
    archive.int64s(name, column);
    if (archive.reading())
      for (std::size_t i = 0; i < n; ++i) items[i].*member = static_cast<Member>(column[i]);
  } else if constexpr (requires(Member & m) {
                         m.data()[0] = 1.0;
                         Member::SizeAtCompileTime;
                       }) {
    constexpr std::size_t k = static_cast<std::size_t>(Member::SizeAtCompileTime);
    std::vector<double> column(n * k);
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < k; ++j) column[i * k + j] = (items[i].*member).data()[j];
    archive.doubles(name, column);
    if (archive.reading())
      for (std::size_t i = 0; i < n; ++i)
        for (std::size_t j = 0; j < k; ++j) (items[i].*member).data()[j] = column[i * k + j];
  } else {
    // std::array<integer, K>
    constexpr std::size_t k = std::tuple_size_v<Member>;
    using Int = typename Member::value_type;
    static_assert(std::is_integral_v<Int>, "member_array: unsupported member type");
    std::vector<std::int64_t> column(n * k);
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < k; ++j) column[i * k + j] = static_cast<std::int64_t>((items[i].*member)[j]);
    archive.int64s(name, column);
    if (archive.reading())
      for (std::size_t i = 0; i < n; ++i)
        for (std::size_t j = 0; j < k; ++j) (items[i].*member)[j] = static_cast<Int>(column[i * k + j]);
  }
}

}  // namespace cosim::state
