#include "core/validate.hpp"

#include <cmath>
#include <initializer_list>

#include "core/errors.hpp"
#include "core/format.hpp"

namespace dembreak {
namespace {
std::string item_of(const DatasetRef& ref, const char* fallback) { return ref.item.empty() ? fallback : ref.item; }

std::string tuple_text(std::initializer_list<std::string> parts) {
  std::string out = "(";
  for (const auto& p : parts) {
    if (out.size() > 1) out += ", ";
    out += p;
  }
  return out += ")";
}

[[noreturn]] void fail(const DatasetRef& ref, const std::string& item, std::size_t index, const std::string& rule,
          const std::string& got) {
  std::string text = ref.file.empty() ? std::string() : ref.file + ": ";
  text.append("dataset ").append(ref.dataset).append(": ").append(item).append(" ").append(std::to_string(index));
  text.append(": must be ").append(rule).append(", got ").append(got);
  throw InputError(text);
}
}  // namespace

void invalid_value(const DatasetRef& ref, std::size_t index, const std::string& rule, const std::string& got) {
  fail(ref, item_of(ref, "entry"), index, rule, got);
}

void require_finite(const DatasetRef& ref, const std::vector<double>& v) {
  for (std::size_t i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i])) fail(ref, item_of(ref, "entry"), i, "finite", num(v[i]));
}

void require_finite(const DatasetRef& ref, const Vec3Array& v) {
  for (std::size_t i = 0; i < v.size(); ++i)
    if (!v[i].allFinite())
      fail(ref, item_of(ref, "row"), i, "finite", tuple_text({num(v[i].x()), num(v[i].y()), num(v[i].z())}));
}

void require_positive(const DatasetRef& ref, const std::vector<double>& v) {
  for (std::size_t i = 0; i < v.size(); ++i)
    if (!(std::isfinite(v[i]) && v[i] > 0)) fail(ref, item_of(ref, "entry"), i, "finite and > 0", num(v[i]));
}

void require_in_range(const DatasetRef& ref, const std::vector<std::int64_t>& v, std::int64_t lo, std::int64_t hi,
                      const std::string& rule) {
  for (std::size_t i = 0; i < v.size(); ++i)
    if (v[i] < lo || v[i] > hi) fail(ref, item_of(ref, "entry"), i, rule, std::to_string(v[i]));
}

void require_pairs(const DatasetRef& ref, const std::vector<std::int64_t>& pairs, std::int64_t n,
                   const std::string& what) {
  const std::string item = item_of(ref, "row");
  for (std::size_t k = 0; k < pairs.size() / 2; ++k) {
    const std::int64_t a = pairs[2 * k], b = pairs[2 * k + 1];
    for (const std::int64_t i : {a, b})
      if (i < 0 || i >= n)
        fail(ref, item, k, std::string("a ").append(what).append(" index in [0, ").append(std::to_string(n)).append(")"),
             std::to_string(i));
    if (a == b)
      fail(ref, item, k, std::string("two different ").append(what).append("s"),
           tuple_text({std::to_string(a), std::to_string(b)}));
  }
}

}  // namespace dembreak
