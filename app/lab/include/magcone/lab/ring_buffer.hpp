// Fixed-capacity ring buffer for plot history: push overwrites the oldest value once full;
// index 0 is the oldest kept value, size() - 1 the newest.
#pragma once

#include <cstddef>
#include <vector>

namespace magcone::lab {

template <class T>
class RingBuffer {
 public:
  explicit RingBuffer(std::size_t capacity = 1) : data_(capacity == 0 ? 1 : capacity) {}

  void push(const T& value) {
    data_[(start_ + size_) % data_.size()] = value;
    if (size_ < data_.size())
      ++size_;
    else
      start_ = (start_ + 1) % data_.size();
  }
  void clear() { start_ = size_ = 0; }
  std::size_t size() const { return size_; }
  std::size_t capacity() const { return data_.size(); }
  bool empty() const { return size_ == 0; }
  const T& operator[](std::size_t i) const { return data_[(start_ + i) % data_.size()]; }
  const T& back() const { return (*this)[size_ - 1]; }

 private:
  std::vector<T> data_;
  std::size_t start_ = 0;
  std::size_t size_ = 0;
};

}  // namespace magcone::lab
