#include "windres/schedule/sequential_legs.hpp"

#include <algorithm>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>

namespace windres {

namespace {

// The drones a construction could not bring to their goals, and a drone to park early for them.
struct Stuck {
  std::vector<int> drones;
  std::string message;
  std::optional<std::pair<int, int>> blocked_by;  // (stuck drone, drone in its way): park it early
};

class Construction {
 public:
  Construction(const StaticClearance& c, const std::vector<Eigen::Vector3d>& starts,
               const std::vector<Eigen::Vector3d>& goals, const PairModes& modes, const Box& room,
               const SequentialOptions& opt)
      : c_(c),
        starts_(starts),
        goals_(goals),
        modes_(modes),
        room_(room),
        opt_(opt),
        pos_(starts),
        done_(starts.size(), false),
        parks_(starts.size(), 0),
        arrives_after_(arrival_order(c, goals, modes)) {}

  // `first`: drones flown before all others, each as soon as it can be (earlier attempts' stuck
  // ones); `make_way`: (drone, drone in its way): the second parks before it takes its goal, and
  // takes it only once the first has arrived.
  SequentialLegs run(const std::vector<int>& first, const std::vector<std::pair<int, int>>& make_way) {
    for (const auto& [d, e] : make_way) waits_for_[e].push_back(d), parks_first_.push_back(e);
    const int n = static_cast<int>(pos_.size());
    for (int d = 0; d < n; ++d)
      if ((pos_[d] - goals_[d]).norm() < 1e-12) done_[d] = true;
    for (long guard = 0; remaining() > 0; ++guard) {
      if (guard > static_cast<long>(n) * (opt_.max_parks_per_drone + 3)) throw stuck();
      if (park_first() || move_first(first) || move_straight() || move_detoured() || park_one()) continue;
      throw stuck();
    }
    std::vector<bool> detoured(pos_.size(), false);
    for (const Leg& leg : out_.legs) detoured[leg.drone] = detoured[leg.drone] || leg.waypoints.size() > 2;
    out_.detoured_drones = static_cast<int>(std::count(detoured.begin(), detoured.end(), true));
    for (int p : parks_) out_.parked_drones += p > 0;
    return out_;
  }

 private:
  int remaining() const { return static_cast<int>(std::count(done_.begin(), done_.end(), false)); }

  // Every other drone (but `absent`) hovering where it is now, seen by drone d, and every parking
  // spot chosen so far: the legs' delays hold a parking spot from before its drone arrives until
  // after it has left.
  std::vector<Hover> others(int d, int absent = -1) const {
    std::vector<Hover> h;
    h.reserve(pos_.size() + ghosts_.size());
    for (int e = 0; e < static_cast<int>(pos_.size()); ++e)
      if (e != d && e != absent) h.push_back(Hover{pos_[e], modes_.of(d, e)});
    for (const auto& [e, q] : ghosts_)
      if (e != d && e != absent) h.push_back(Hover{q, modes_.of(d, e)});
    return h;
  }
  bool goal_free(int d, const std::vector<Hover>& hovers) const { return c_.pose_clear(goals_[d], hovers); }

  void fly(int d, std::vector<Eigen::Vector3d> waypoints, bool to_goal) {
    for (std::size_t k = 0; k + 1 < waypoints.size(); ++k)
      flown_.push_back(Flown{d, StraightLineMotion(waypoints[k], waypoints[k + 1], c_.profile().limits())});
    pos_[d] = waypoints.back();
    done_[d] = to_goal;
    out_.legs.push_back(Leg{d, std::move(waypoints)});
  }

  // Drones not on their goals yet, in index order.
  std::vector<int> candidates() const {
    std::vector<int> ds;
    for (int d = 0; d < static_cast<int>(pos_.size()); ++d)
      if (!done_[d]) ds.push_back(d);
    return ds;
  }

  bool move_straight() {
    bool moved = false;
    for (bool again = true; again;) {
      again = false;
      for (int d : candidates()) {
        if (!may_take_goal(d)) continue;
        const std::vector<Hover> h = others(d);
        if (goal_free(d, h) && c_.flight_clear(pos_[d], goals_[d], h)) {
          fly(d, {pos_[d], goals_[d]}, true);
          moved = again = true;
        }
      }
    }
    return moved;
  }

  Stuck stuck() const { return Stuck{candidates(), stuck_message(), blocker()}; }

  // May drone e fly to its goal now (it is not making way for a drone still on its way, and no
  // drone that could not arrive beside it is still to come)?
  bool may_take_goal(int e) const {
    auto arrived = [&](int d) { return done_[d]; };
    if (!std::all_of(arrives_after_[e].begin(), arrives_after_[e].end(), arrived)) return false;
    const auto it = waits_for_.find(e);
    if (it == waits_for_.end()) return true;
    return std::all_of(it->second.begin(), it->second.end(), arrived);
  }

  // For each drone e, the drones d that can arrive at their goals only before e arrives at its
  // own: every slow last flight into d's goal meets e hovering at its goal, but e can arrive
  // beside d. (A drone that reached its goal cannot leave it again, so the order is forced.)
  static std::vector<std::vector<int>> arrival_order(const StaticClearance& c,
                                                     const std::vector<Eigen::Vector3d>& goals,
                                                     const PairModes& modes) {
    const int n = static_cast<int>(goals.size());
    std::vector<std::vector<int>> after(n);
    for (int d = 0; d < n; ++d)
      for (int e = 0; e < n; ++e) {
        if (e == d || (goals[d] - goals[e]).norm() > c.reach_xy() + c.reach_z()) continue;
        const Compatibility m = modes.of(d, e);
        if (!c.arrival_clear(goals[d], goals[e], m) && c.arrival_clear(goals[e], goals[d], m)) after[e].push_back(d);
      }
    return after;
  }

  // Drone d flies to a parking spot, which stays held for the others from now on.
  void park(int d, std::vector<Eigen::Vector3d> path) {
    ++parks_[d];
    ghosts_.emplace_back(d, path.back());
    fly(d, std::move(path), false);
  }

  // The first drone that makes way and has not parked yet parks now, if it can.
  bool park_first() {
    for (int e : parks_first_) {
      if (done_[e] || parks_[e] > 0 || may_take_goal(e)) continue;
      if (auto path = park_path(e)) {
        park(e, std::move(*path));
        return true;
      }
    }
    return false;
  }

  // The first of `first` that can fly to its goal now does.
  bool move_first(const std::vector<int>& first) {
    for (int d : first) {
      if (done_[d] || !may_take_goal(d)) continue;
      const std::vector<Hover> h = others(d);
      if (!goal_free(d, h)) continue;
      if (auto path = find_path(c_, pos_[d], goals_[d], h, room_, opt_.path)) {
        fly(d, std::move(*path), true);
        return true;
      }
    }
    return false;
  }

  // Drone d's current hovers plus every other drone's start and goal, except those its own
  // endpoints already clash with: a path clear of these meets no drone at rest, whenever it flies,
  // so it adds no ordering to the schedule (only timing with other flights).
  std::vector<Hover> every_pose(int d) const {
    std::vector<Hover> h = others(d);
    for (int e = 0; e < static_cast<int>(pos_.size()); ++e) {
      if (e == d) continue;
      const Compatibility m = modes_.of(d, e);
      for (const Eigen::Vector3d& q : {starts_[e], goals_[e]})
        if (!c_.hover_clash(pos_[d], q, m) && !c_.hover_clash(goals_[d], q, m)) h.push_back(Hover{q, m});
    }
    return h;
  }

  // Among the drones whose goal is free, the standard detour that costs least over the straight
  // line; a detour clear of every pose is preferred unless it costs more than kUniversalPremium
  // times the quickest one. Failing both, the first lattice path found (it costs far more).
  static constexpr double kUniversalPremium = 1.25;

  bool move_detoured() {
    PathSearchOptions quick = opt_.path;
    quick.lattice_search = false;
    int best = -1;
    std::vector<Eigen::Vector3d> best_path;
    double best_cost = 1e300;
    const MotionLimits& limits = c_.profile().limits();
    for (int d : candidates()) {
      if (!may_take_goal(d)) continue;
      const std::vector<Hover> h = others(d);
      if (!goal_free(d, h)) continue;
      auto path = find_path(c_, pos_[d], goals_[d], h, room_, quick);
      if (!path) continue;
      double t = path_duration(*path, limits);
      if (auto universal = find_path(c_, pos_[d], goals_[d], every_pose(d), room_, quick)) {
        const double tu = path_duration(*universal, limits);
        if (tu <= kUniversalPremium * t) path = std::move(universal), t = tu;
      }
      const double cost = t - path_duration({pos_[d], goals_[d]}, limits);
      if (cost < best_cost) best = d, best_cost = cost, best_path = std::move(*path);
    }
    for (int d : best < 0 && opt_.path.lattice_search ? candidates() : std::vector<int>{}) {
      if (!may_take_goal(d) || !worth_a_lattice_search(d)) continue;
      const std::vector<Hover> h = others(d);
      if (!goal_free(d, h)) continue;
      if (auto path = find_path(c_, pos_[d], goals_[d], h, room_, opt_.path)) {
        best = d;
        best_path = std::move(*path);
        break;
      }
      lattice_failed_at_[d] = out_.legs.size();
    }
    if (best < 0) return false;
    fly(best, std::move(best_path), true);
    return true;
  }

  // A lattice search that failed can only succeed once some drone near the way has moved.
  bool worth_a_lattice_search(int d) const {
    const auto it = lattice_failed_at_.find(d);
    if (it == lattice_failed_at_.end()) return true;
    const double near = 2.0 * (c_.reach_xy() + c_.reach_z());
    for (std::size_t k = it->second; k < out_.legs.size(); ++k)
      for (const Eigen::Vector3d* p : {&out_.legs[k].waypoints.front(), &out_.legs[k].waypoints.back()})
        if (distance_to_segment(*p, pos_[d], goals_[d]) < near) return true;
    return false;
  }

  // How many remaining drones' goals drone d's position blocks.
  int goals_blocked_by(int d) const {
    int k = 0;
    for (int e : candidates())
      if (e != d && c_.hover_clash(goals_[e], pos_[d], modes_.of(d, e))) ++k;
    return k;
  }

  // A spot near drone d's position, clear of every drone and every remaining goal (and of the
  // flight `keep_clear` of drone `for_drone`, when given).
  std::optional<std::vector<Eigen::Vector3d>> park_path(int d, const std::vector<Eigen::Vector3d>* keep_clear = nullptr,
                                                        int for_drone = -1) const {
    std::vector<Hover> h = others(d);
    std::vector<Hover> avoid = h;
    for (int e : candidates())
      if (e != d) avoid.push_back(Hover{goals_[e], modes_.of(d, e)});
    std::vector<std::pair<double, Eigen::Vector3d>> spots;  // (flight time there, spot)
    auto add = [&](const Eigen::Vector3d& offset) {
      spots.emplace_back(path_duration({pos_[d], pos_[d] + offset}, c_.profile().limits()), pos_[d] + offset);
    };
    for (double r : {0.35, 0.5, 0.7, 1.0, 1.4, 2.0})
      for (int k = 0; k < 12; ++k)
        for (double dz : {0.0, 0.4, -0.4, 0.9, -0.9})
          add(Eigen::Vector3d(r * std::cos(k * M_PI / 6.0), r * std::sin(k * M_PI / 6.0), dz));
    for (double dz : {0.9, -0.9, 1.3, -1.3}) add(Eigen::Vector3d(0, 0, dz));
    std::sort(spots.begin(), spots.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
    for (const auto& [t, q] : spots) {
      if (!room_.contains(q) || !c_.pose_clear(q, avoid) || crossed_by_others(d, q)) continue;
      if (keep_clear && crosses(*keep_clear, q, modes_.of(d, for_drone))) continue;
      if (auto path = find_path(c_, pos_[d], q, h, room_, opt_.path)) return path;
    }
    return std::nullopt;
  }

  bool crosses(const std::vector<Eigen::Vector3d>& path, const Eigen::Vector3d& q, Compatibility mode) const {
    for (std::size_t k = 0; k + 1 < path.size(); ++k)
      if (c_.flight_clash(StraightLineMotion(path[k], path[k + 1], c_.profile().limits()), q, mode)) return true;
    return false;
  }

  // For a drone whose goal is free but which finds no way there: one drone hovering in its way
  // whose absence would open one. The next attempt parks that drone before it gets there (a drone
  // that reached its goal cannot leave it again: the delays hold a goal from arrival on).
  std::optional<std::pair<int, int>> blocker() const {
    const double reach = c_.reach_xy() + c_.reach_z();
    for (int d : candidates()) {
      if (!goal_free(d, others(d))) continue;
      std::vector<std::pair<double, int>> near;
      for (int e = 0; e < static_cast<int>(pos_.size()); ++e) {
        const double dist = distance_to_segment(pos_[e], pos_[d], goals_[d]);
        if (e != d && dist < 2.0 * reach) near.emplace_back(dist, e);
      }
      std::sort(near.begin(), near.end());
      for (std::size_t k = 0; k < near.size() && k < kMakeWayTries; ++k) {
        const int e = near[k].second;
        if (find_path(c_, pos_[d], goals_[d], others(d, e), room_, opt_.path)) return std::make_pair(d, e);
      }
    }
    return std::nullopt;
  }
  static constexpr std::size_t kMakeWayTries = 12;

  static double distance_to_segment(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    const Eigen::Vector3d ab = b - a;
    const double t = ab.squaredNorm() > 0 ? std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
    return (a + t * ab - p).norm();
  }

  // Has another drone already flown past q? (Its delays would then meet the spot's hold.)
  bool crossed_by_others(int d, const Eigen::Vector3d& q) const {
    for (const Flown& f : flown_)
      if (f.drone != d && c_.flight_clash(f.segment, q, modes_.of(d, f.drone))) return true;
    return false;
  }

  bool park_one() {
    std::vector<std::pair<int, int>> by_blocking;
    for (int d : candidates())
      if (parks_[d] < opt_.max_parks_per_drone) by_blocking.emplace_back(-goals_blocked_by(d), d);
    std::sort(by_blocking.begin(), by_blocking.end());
    for (const auto& [neg, d] : by_blocking) {
      if (neg == 0) break;  // parking it frees no goal
      if (auto path = park_path(d)) {
        park(d, std::move(*path));
        return true;
      }
    }
    return false;
  }

  std::string stuck_message() const {
    std::ostringstream msg;
    msg << "no room for the detours: ";
    int shown = 0;
    for (int d : candidates()) {
      if (shown++ == 8) {
        msg << ", ...";
        break;
      }
      const std::vector<Hover> h = others(d);
      msg << (shown > 1 ? "; " : "") << "drone " << d;
      if (!goal_free(d, h)) {
        msg << "'s goal is taken by drone";
        for (int e = 0; e < static_cast<int>(pos_.size()); ++e)
          if (e != d && c_.hover_clash(goals_[d], pos_[e], modes_.of(d, e))) msg << ' ' << e;
      } else {
        msg << " finds no clear path to its goal";
      }
    }
    msg << " (" << remaining() << " drones left; a larger arena or spacing would leave room)";
    return msg.str();
  }

  const StaticClearance& c_;
  const std::vector<Eigen::Vector3d>& starts_;
  const std::vector<Eigen::Vector3d>& goals_;
  const PairModes& modes_;
  const Box& room_;
  const SequentialOptions& opt_;
  std::vector<Eigen::Vector3d> pos_;
  std::vector<bool> done_;
  std::vector<int> parks_;
  struct Flown {
    int drone;
    StraightLineMotion segment;
  };
  std::vector<Flown> flown_;
  std::vector<std::pair<int, Eigen::Vector3d>> ghosts_;
  std::map<int, std::size_t> lattice_failed_at_;  // drone -> legs flown when its lattice search failed
  std::map<int, std::vector<int>> waits_for_;  // drone -> the drones that must arrive before it takes its goal
  std::vector<std::vector<int>> arrives_after_;  // drone -> the drones whose arrival beside it is impossible
  std::vector<int> parks_first_;               // drones making way: they park before they take their goals
  SequentialLegs out_;
};

}  // namespace

SequentialLegs sequential_legs(const StaticClearance& clearance, const std::vector<Eigen::Vector3d>& starts,
                               const std::vector<Eigen::Vector3d>& goals, const PairModes& modes, const Box& room,
                               const SequentialOptions& options) {
  if (starts.size() != goals.size()) throw std::invalid_argument("sequential legs: as many starts as goals needed");
  // Prioritised planning's usual remedy: a drone that finds no way late gets to fly first; and
  // the drone that would be in its way parks before it takes its goal.
  std::vector<int> first;
  std::vector<std::pair<int, int>> make_way;
  for (int attempt = 0;; ++attempt) {
    try {
      return Construction(clearance, starts, goals, modes, room, options).run(first, make_way);
    } catch (const Stuck& stuck) {
      bool changed = false;
      auto promote = [&](int d) {
        if (std::find(first.begin(), first.end(), d) == first.end()) first.insert(first.begin(), d), changed = true;
      };
      for (int d : stuck.drones) {
        promote(d);
        // The drones waiting on its goal must leave before it can arrive: they fly first of all.
        for (int e = 0; e < static_cast<int>(starts.size()); ++e)
          if (e != d && clearance.hover_clash(goals[d], starts[e], modes.of(d, e))) promote(e);
      }
      if (stuck.blocked_by) {
        const auto [d, e] = *stuck.blocked_by;
        if (std::find(make_way.begin(), make_way.end(), std::make_pair(d, e)) == make_way.end())
          make_way.emplace_back(d, e), changed = true;
        promote(d);
      }
      if (attempt >= options.max_attempts || !changed) throw std::runtime_error(stuck.message);
    }
  }
}

}  // namespace windres
