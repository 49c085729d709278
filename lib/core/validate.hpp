#pragma once
// Checks of the numbers read from input files, with one message form for every reader
// (docs/architecture.md, "Conventions"):
//   <file>: dataset <dataset>: <item> <index>: must be <rule>, got <value>
// e.g. "packing.h5: dataset /particles/radius: entry 1: must be finite and > 0, got -0.001".
#include <cstdint>
#include <string>
#include <vector>

#include "core/vec.hpp"

namespace dembreak {

/// Where the checked values come from. `item` names one element ("entry", "row", "bond"); empty
/// means "entry" for scalars and "row" for N×3 data.
struct DatasetRef {
  std::string file, dataset, item;
};

/// Throws InputError in the form above for element `index`.
[[noreturn]] void invalid_value(const DatasetRef& ref, std::size_t index, const std::string& rule,
                                const std::string& got);

/// Every value finite.
void require_finite(const DatasetRef& ref, const std::vector<double>& v);
/// Every row finite (the message shows the row).
void require_finite(const DatasetRef& ref, const Vec3Array& v);
/// Every value finite and > 0.
void require_positive(const DatasetRef& ref, const std::vector<double>& v);
/// Every value an integer in [lo, hi]; `rule` says what the values mean ("0 or 1").
void require_in_range(const DatasetRef& ref, const std::vector<std::int64_t>& v, std::int64_t lo, std::int64_t hi,
                      const std::string& rule);
/// `pairs` (flattened M×2): every entry an index in [0, n) of a `what` ("particle"), the two of a
/// row different. The item defaults to "row".
void require_pairs(const DatasetRef& ref, const std::vector<std::int64_t>& pairs, std::int64_t n,
                   const std::string& what);

}  // namespace dembreak
