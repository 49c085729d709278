#include "analysis/fragments.hpp"

#include <algorithm>
#include <numeric>
#include <string>

#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/breadth_first_search.hpp>
#include <boost/graph/compressed_sparse_row_graph.hpp>

#include "core/errors.hpp"

namespace dembreak {
namespace {

// Both directions of every intact bond in a CSR graph: the undirected adjacency of the BFS.
using Graph = boost::compressed_sparse_row_graph<boost::directedS>;

class ComponentRecorder : public boost::default_bfs_visitor {
 public:
  ComponentRecorder(std::vector<std::int64_t>& component, std::int64_t id) : component_(component), id_(id) {}
  template <class Vertex, class G>
  void discover_vertex(Vertex v, const G&) const {
    component_[v] = id_;
  }

 private:
  std::vector<std::int64_t>& component_;
  std::int64_t id_;
};

}  // namespace

std::size_t Fragments::singletons() const {
  return static_cast<std::size_t>(std::count(particle_count.begin(), particle_count.end(), 1));
}

std::vector<std::int64_t> intact_components(std::size_t n, std::span<const std::int64_t> pairs,
                                            std::span<const std::uint8_t> intact) {
  if (pairs.size() != 2 * intact.size())
    throw InputError("bonds: " + std::to_string(pairs.size() / 2) + " index pairs but " +
                     std::to_string(intact.size()) + " intact flags");
  std::vector<std::pair<std::size_t, std::size_t>> edges;
  edges.reserve(2 * intact.size());
  for (std::size_t k = 0; k < intact.size(); ++k) {
    const auto a = pairs[2 * k], b = pairs[2 * k + 1];
    if (a < 0 || b < 0 || static_cast<std::size_t>(a) >= n || static_cast<std::size_t>(b) >= n)
      throw InputError("bond " + std::to_string(k) + ": particle index out of range [0, " + std::to_string(n) +
                       "), got (" + std::to_string(a) + ", " + std::to_string(b) + ")");
    if (!intact[k]) continue;
    edges.emplace_back(static_cast<std::size_t>(a), static_cast<std::size_t>(b));
    edges.emplace_back(static_cast<std::size_t>(b), static_cast<std::size_t>(a));
  }
  const Graph g(boost::edges_are_unsorted_multi_pass, edges.begin(), edges.end(), n);

  std::vector<std::int64_t> component(n, -1);
  std::vector<boost::default_color_type> color(n, boost::white_color);
  const auto color_map = boost::make_iterator_property_map(color.begin(), get(boost::vertex_index, g));
  boost::queue<Graph::vertex_descriptor> queue;
  std::int64_t next = 0;
  for (std::size_t s = 0; s < n; ++s) {
    if (component[s] >= 0) continue;
    // breadth_first_visit does not re-initialise the colours, so the whole loop stays linear.
    boost::breadth_first_visit(g, s, queue, ComponentRecorder(component, next++), color_map);
  }
  return component;
}

Fragments label_fragments(const Vec3Array& position, std::span<const double> mass,
                          std::span<const std::int64_t> pairs, std::span<const std::uint8_t> intact) {
  const std::size_t n = position.size();
  if (mass.size() != n)
    throw InputError("particles: " + std::to_string(n) + " positions but " + std::to_string(mass.size()) + " masses");
  const auto component = intact_components(n, pairs, intact);
  const std::size_t count = n ? static_cast<std::size_t>(*std::max_element(component.begin(), component.end())) + 1 : 0;

  std::vector<double> m(count, 0.0);
  for (std::size_t i = 0; i < n; ++i) m[static_cast<std::size_t>(component[i])] += mass[i];
  // Components are already numbered by lowest particle index, so a stable sort on mass alone
  // breaks ties by lowest particle index.
  std::vector<std::size_t> order(count);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return m[a] > m[b]; });
  std::vector<std::int64_t> rank(count);
  for (std::size_t r = 0; r < count; ++r) rank[order[r]] = static_cast<std::int64_t>(r);

  Fragments f;
  f.fragment.resize(n);
  f.mass.assign(count, 0.0);
  f.particle_count.assign(count, 0);
  f.centroid.assign(count, Vec3::Zero());
  for (std::size_t i = 0; i < n; ++i) {
    const auto id = rank[static_cast<std::size_t>(component[i])];
    const auto fi = static_cast<std::size_t>(id);
    f.fragment[i] = id;
    f.mass[fi] += mass[i];
    f.particle_count[fi] += 1;
    f.centroid[fi] += mass[i] * position[i];
  }
  for (std::size_t k = 0; k < count; ++k) f.centroid[k] /= f.mass[k];
  return f;
}

std::vector<std::vector<std::int64_t>> fragment_members(std::span<const std::int64_t> fragment, std::size_t count) {
  std::vector<std::vector<std::int64_t>> members(count);
  for (std::size_t i = 0; i < fragment.size(); ++i) {
    const auto id = fragment[i];
    if (id < 0 || static_cast<std::size_t>(id) >= count)
      throw InputError("particle " + std::to_string(i) + ": fragment id out of range [0, " + std::to_string(count) +
                       "), got " + std::to_string(id));
    members[static_cast<std::size_t>(id)].push_back(static_cast<std::int64_t>(i));
  }
  return members;
}

}  // namespace dembreak
