// balsim — storage kept between runs: a vector's elements (with their strings and vectors)
// parked while the vector is empty and handed back, in their old positions, as it refills.
//
// A study flies thousands of flights per thread, each producing a list of events and stages
// whose strings and state vectors would otherwise be allocated afresh for every flight. A
// Recycler keeps them: recycle(v) empties v into the spares, next(v) appends the element that
// held that position before (or a new one). Refilling v to no more elements than before
// allocates nothing, provided each element's contents fit the storage it brought back. The
// caller sets every member of the element next() returns (it holds the old values).
#pragma once

#include <cstddef>
#include <utility>
#include <vector>

namespace balsim {

/// Event records a kept run makes room for at its first run (a flight records 10–30; the
/// driver's hits, a flight's time events and its event records alike), and the name length each
/// has room for ("propellant_exhausted:" and a stage name of up to 26 characters), so that names
/// moving between slots from run to run (a failed stage drops its events) need no new storage.
inline constexpr std::size_t kPreparedEvents = 64, kEventNameRoom = 48;

template <class T>
class Recycler {
 public:
  /// Moves every element of v to the spares (v ends empty, its capacity kept).
  void recycle(std::vector<T>& v) {
    if (spare_.capacity() < spare_.size() + v.size()) spare_.reserve(2 * (spare_.size() + v.size()));
    while (!v.empty()) {  // from the back, so that the spares' back is v's first element
      spare_.push_back(std::move(v.back()));
      v.pop_back();
    }
  }
  /// Once per recycler: `extra` more spare elements, each passed to `init` (which reserves their
  /// storage), and room in v for them — called before a kept vector's first fill, so that the
  /// first runs already fill up to `extra` elements without allocating, or after it, so that a
  /// later run needing more elements than the first (a dispersed flight with an event the first
  /// did not have) still allocates nothing. They are handed out only after every element the
  /// last run held.
  template <class Init>
  void top_up(std::vector<T>& v, std::size_t extra, Init init) {
    if (topped_) return;
    topped_ = true;
    spare_.reserve(spare_.size() + v.size() + extra);
    spare_.insert(spare_.begin(), extra, T{});
    for (std::size_t k = 0; k < extra; ++k) init(spare_[k]);
    v.reserve(v.size() + extra);
  }
  /// Appends to v the spare element that held this position (a default one if none) and
  /// returns it: its members hold stale values, to be overwritten.
  T& next(std::vector<T>& v) {
    if (spare_.empty()) {
      v.emplace_back();
      // Room for every element to come back: recycle() then never allocates.
      if (spare_.capacity() < v.size()) spare_.reserve(v.capacity());
    } else {
      v.push_back(std::move(spare_.back()));
      spare_.pop_back();
    }
    return v.back();
  }

 private:
  std::vector<T> spare_;
  bool topped_ = false;
};

/// Room for `need` elements in v, with headroom (2·need + 16) when it has less: a kept buffer
/// sized by its first run then also holds later runs' larger needs without allocating.
template <class T>
void reserve_with_headroom(std::vector<T>& v, std::size_t need) {
  if (v.capacity() < need) v.reserve(2 * need + 16);
}

}  // namespace balsim
