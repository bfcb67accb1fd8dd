#pragma once
// Mini-batches for the planning core's trainers (the GRU refiner, the learned cost volume):
// pointers to the items, in order (evaluation) or in an epoch's seeded shuffle (training).

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <utility>
#include <vector>

#include "core/math/random.hpp"

namespace occloop {

// The items in consecutive batches of at most `batch_size` (>= 1), in the order of `order`.
template <class T>
std::vector<std::vector<const T*>> batchesOf(const std::vector<T>& items, const std::vector<std::size_t>& order,
                                             int batch_size) {
  std::vector<std::vector<const T*>> out;
  for (std::size_t start = 0; start < order.size(); start += batch_size) {
    std::vector<const T*>& batch = out.emplace_back();
    for (std::size_t k = start; k < std::min(order.size(), start + batch_size); ++k) batch.push_back(&items[order[k]]);
  }
  return out;
}

template <class T>
std::vector<std::vector<const T*>> batchesOf(const std::vector<T>& items, int batch_size) {
  std::vector<std::size_t> order(items.size());
  std::iota(order.begin(), order.end(), 0);
  return batchesOf(items, order, batch_size);
}

// The batches of one training epoch: a Fisher-Yates shuffle seeded by (seed, epoch).
template <class T>
std::vector<std::vector<const T*>> shuffledBatchesOf(const std::vector<T>& items, int batch_size, std::uint64_t seed,
                                                     std::uint64_t epoch) {
  std::vector<std::size_t> order(items.size());
  std::iota(order.begin(), order.end(), 0);
  Random rng(seed + 1000003 * epoch);
  for (std::size_t i = order.size(); i > 1; --i) std::swap(order[i - 1], order[rng.next() % i]);
  return batchesOf(items, order, batch_size);
}

}  // namespace occloop
