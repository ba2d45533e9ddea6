#pragma once
/// JPS's open list (private to src/search/jps.cpp).
#include <cstddef>
#include <vector>

#include "chargenav/search/jps.hpp"

namespace chargenav::detail {

/// The open list: a binary max-heap under `worse` (lower F first, then higher G:
/// deeper nodes first on an F plateau), on the workspace's storage (the store's size
/// is its capacity; n_ entries live). NB: push and pop are libstdc++'s push_heap /
/// pop_heap steps written out; with the slot below, entries equal in both F and G
/// may leave in another order (any order of those is a valid A* tie-break).
/// NB: one entry is held in front of the heap: the best pushed since the last pop
/// unless the heap holds a better one. A pop takes the better of it and the heap's
/// top, so the open list still yields a best entry; it saves the heap operations
/// of the common case where a successor is expanded next (in an open room, every
/// jump point on the way to the goal keeps F).
class JpsOpenList {
 public:
  using Entry = JpsWorkspace::Entry;
  explicit JpsOpenList(std::vector<Entry>& store) : store_(store), heap_(store.data()), cap_(store.size()) {}
  bool empty() const noexcept { return !has_slot_ && n_ == 0; }
  void push(double f, double g, int idx, int dir) {
    const Entry e{f, g, idx, dir};
    if (!has_slot_) {
      slot_ = e;
      has_slot_ = true;
    } else if (worse(slot_, e)) {
      heap_push(slot_);
      slot_ = e;
    } else {
      heap_push(e);
    }
  }
  Entry pop() {
    if (has_slot_ && (n_ == 0 || !worse(slot_, heap_[0]))) {
      has_slot_ = false;
      return slot_;
    }
    return heap_pop();
  }

 private:
  static bool worse(const Entry& x, const Entry& y) noexcept { return x.f > y.f || (x.f == y.f && x.g < y.g); }
  void sift_up(std::size_t hole, Entry e) {
    std::size_t parent = (hole - 1) / 2;
    while (hole > 0 && worse(heap_[parent], e)) {
      heap_[hole] = heap_[parent];
      hole = parent;
      parent = (hole - 1) / 2;
    }
    heap_[hole] = e;
  }
  void heap_push(const Entry& e) {
    if (n_ == cap_) {
      store_.resize(n_ * 2 + 16);
      heap_ = store_.data();
      cap_ = store_.size();
    }
    sift_up(n_++, e);
  }
  Entry heap_pop() {
    const Entry top = heap_[0];
    const Entry last = heap_[--n_];
    if (n_ > 0) {  // move the hole at 0 down to a leaf along the better children, then place `last`
      std::size_t hole = 0, child = 0;
      while (child < (n_ - 1) / 2) {
        child = 2 * (child + 1);
        if (worse(heap_[child], heap_[child - 1])) --child;
        heap_[hole] = heap_[child];
        hole = child;
      }
      if ((n_ & 1) == 0 && child == (n_ - 2) / 2) {
        child = 2 * (child + 1);
        heap_[hole] = heap_[child - 1];
        hole = child - 1;
      }
      sift_up(hole, last);
    }
    return top;
  }

  std::vector<Entry>& store_;
  Entry* heap_;
  std::size_t n_ = 0, cap_;
  Entry slot_{};
  bool has_slot_ = false;
};

}  // namespace chargenav::detail
