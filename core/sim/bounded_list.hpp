// BoundedList: a list of at most N values kept in place, for the short
// candidate lists the contact-set choice builds at every reset (a handful of
// phases, surfaces or slider states). The trajectory sensitivities take each
// reset once per key, where a std::vector's allocation and release per list
// cost about as much as the list's use.
#pragma once

#include <array>
#include <cstddef>
#include <initializer_list>
#include <stdexcept>

namespace stepsynth {

template <class T, std::size_t N>
class BoundedList {
 public:
  BoundedList() = default;
  BoundedList(std::initializer_list<T> values) {
    for (const T& v : values) push_back(v);
  }
  /// Appends `value`; more than N values is a programming error (throws).
  void push_back(const T& value) {
    if (size_ == N) throw std::length_error("BoundedList: more values than its capacity");
    items_[size_++] = value;
  }
  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  const T& front() const { return items_[0]; }
  const T& operator[](std::size_t i) const { return items_[i]; }
  const T* begin() const { return items_.data(); }
  const T* end() const { return items_.data() + size_; }

 private:
  std::array<T, N> items_{};
  std::size_t size_ = 0;
};

}  // namespace stepsynth
