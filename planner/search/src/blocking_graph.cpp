#include "rsc/search/blocking_graph.h"

#include <algorithm>
#include <limits>
#include <tuple>

namespace rsc {
namespace {

class RemovalSearch {
 public:
  RemovalSearch(const BlockingGraph& g, std::mt19937_64& rng, int max_nodes)
      : g_(g),
        rng_(rng),
        max_nodes_(max_nodes),
        chosen_(g.options.size(), -1),
        inset_(g.options.size(), 0) {}

  void run(int target) {
    queue_.push_back(target);
    inset_[static_cast<std::size_t>(target)] = 1;
    dfs(0);
  }

  bool found() const { return !best_chosen_.empty(); }
  bool cut() const { return cut_; }
  int nodes() const { return nodes_; }

  // Blockers before the objects they block; among the ready ones the
  // lowest index first.
  RemovalPlan plan() const {
    RemovalPlan p;
    std::vector<char> done(g_.options.size(), 0);
    std::vector<int> left = best_queue_;
    std::sort(left.begin(), left.end());
    while (!left.empty()) {
      for (std::size_t i = 0; i < left.size(); ++i) {
        const int o = left[i];
        const auto& blockers = option(o).blockers;
        if (std::all_of(blockers.begin(), blockers.end(),
                        [&](int b) { return done[static_cast<std::size_t>(b)] != 0; })) {
          p.order.push_back(o);
          p.option.push_back(best_chosen_[static_cast<std::size_t>(o)]);
          done[static_cast<std::size_t>(o)] = 1;
          left.erase(left.begin() + static_cast<long>(i));
          break;
        }
      }
    }
    return p;
  }

 private:
  const AccessOption& option(int o) const {
    return g_.options[static_cast<std::size_t>(o)]
                     [static_cast<std::size_t>(best_chosen_[static_cast<std::size_t>(o)])];
  }

  // `to` reached from `from` through the chosen options' blockers.
  bool reaches(int from, int to) const {
    std::vector<int> stack{from};
    std::vector<char> seen(g_.options.size(), 0);
    while (!stack.empty()) {
      const int x = stack.back();
      stack.pop_back();
      if (x == to) return true;
      if (seen[static_cast<std::size_t>(x)]) continue;
      seen[static_cast<std::size_t>(x)] = 1;
      const int c = chosen_[static_cast<std::size_t>(x)];
      if (c < 0) continue;
      for (int b : g_.options[static_cast<std::size_t>(x)][static_cast<std::size_t>(c)].blockers)
        stack.push_back(b);
    }
    return false;
  }

  void dfs(std::size_t pos) {
    if (nodes_++ >= max_nodes_) {
      cut_ = true;
      return;
    }
    if (queue_.size() >= best_size_) return;
    if (pos == queue_.size()) {
      best_size_ = queue_.size();
      best_chosen_ = chosen_;
      best_queue_ = queue_;
      return;
    }
    const int o = queue_[pos];
    const auto& opts = g_.options[static_cast<std::size_t>(o)];
    // (new objects, random tie-break, option)
    std::vector<std::tuple<std::size_t, std::uint64_t, int>> order;
    for (std::size_t i = 0; i < opts.size(); ++i) {
      std::size_t fresh = 0;
      bool ok = true;
      for (int b : opts[i].blockers) {
        if (b == o || g_.fixed[static_cast<std::size_t>(b)]) ok = false;
        if (!inset_[static_cast<std::size_t>(b)]) ++fresh;
      }
      if (ok) order.emplace_back(fresh, rng_(), static_cast<int>(i));
    }
    std::sort(order.begin(), order.end());
    for (const auto& [fresh, key, i] : order) {
      (void)key;
      if (queue_.size() + fresh >= best_size_) break;  // sorted: no better one follows
      const auto& blockers = opts[static_cast<std::size_t>(i)].blockers;
      // A blocker that (through the choices made) waits for o closes a cycle.
      bool cycle = false;
      for (int b : blockers)
        if (inset_[static_cast<std::size_t>(b)] && reaches(b, o)) cycle = true;
      if (cycle) continue;
      chosen_[static_cast<std::size_t>(o)] = i;
      const std::size_t mark = queue_.size();
      for (int b : blockers)
        if (!inset_[static_cast<std::size_t>(b)]) {
          inset_[static_cast<std::size_t>(b)] = 1;
          queue_.push_back(b);
        }
      dfs(pos + 1);
      for (std::size_t k = mark; k < queue_.size(); ++k)
        inset_[static_cast<std::size_t>(queue_[k])] = 0;
      queue_.resize(mark);
      chosen_[static_cast<std::size_t>(o)] = -1;
      if (cut_) return;
    }
  }

  const BlockingGraph& g_;
  std::mt19937_64& rng_;
  const int max_nodes_;
  int nodes_ = 0;
  bool cut_ = false;
  std::vector<int> chosen_;
  std::vector<char> inset_;
  std::vector<int> queue_;
  std::size_t best_size_ = std::numeric_limits<std::size_t>::max();
  std::vector<int> best_chosen_, best_queue_;
};

}  // namespace

std::optional<RemovalPlan> planRemovals(const BlockingGraph& graph, int target,
                                        std::mt19937_64& rng, int max_nodes,
                                        RemovalSearchStats* stats) {
  if (target < 0 || target >= static_cast<int>(graph.options.size())) return std::nullopt;
  RemovalSearch search(graph, rng, max_nodes);
  search.run(target);
  if (stats) {
    stats->nodes = search.nodes();
    stats->exhausted = !search.cut();
  }
  if (!search.found()) return std::nullopt;
  return search.plan();
}

}  // namespace rsc
