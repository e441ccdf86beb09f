#include "windres/sim/neighbor_lists.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace windres::sim {

namespace {
// Sorts the sources found for one receiver into index order (a receiver has a handful).
void sort_tail(std::vector<int>& list, std::size_t from) {
  for (std::size_t a = from + 1; a < list.size(); ++a)
    for (std::size_t b = a; b > from && list[b - 1] > list[b]; --b) std::swap(list[b - 1], list[b]);
}
}  // namespace

NeighborLists::NeighborLists(const StepSettings& settings, const DownwashModel& model, const DroneParams& drone)
    : s_(settings), model_(model), drone_(drone) {}

bool NeighborLists::needs_rebuild(const Drift& drift) const {
  if (s_.n == 0) return true;
  const double shift = std::max(s_.wake_lag * drift.turned, s_.shape_growth * std::sqrt(drift.sped));
  return !(2.0 * drift.moved + shift < s_.skin - kSkinSlack);
}

// Until the next build the cut stays below the bound that build_pairs sorts by: the smallest
// separation only decreases, and the farthest a drone moved, moved_far < sqrt(3) skin / 2 (the
// rebuild rule keeps each drone's displacement along every axis below skin / 2).
double NeighborLists::pair_cut(double min_separation, const Drift* drift) const {
  const double moved_far = drift ? std::sqrt(drift->moved2) : 0.0;
  // Farther pairs are now farther apart than 2 moved_far less, hence than both the smallest
  // separation so far (capped at the separation radius: farther pairs are not booked; a pair at
  // exactly that distance may still tie) and the body-overlap distance.
  return std::max(std::min(min_separation, s_.sep_r), s_.collide_reach) + 2.0 * moved_far + kSkinSlack;
}

void NeighborLists::source_reach(const Eigen::Vector3d& uj, SourceReach& s) const {
  for (int k = 0; k < DownwashModel::kSlabs; ++k)  // stay unset with the wind off
    s.blo[k] = s.bhi[k] = Eigen::Vector3d::Zero();
  s.slo = s.shi = Eigen::Vector3d::Zero();
  if (s_.shape) {
    const double scale = 1.0 + drone_.wind_growth_per_speed * uj.norm();
    s.slo = Eigen::Vector3d(-s_.shape_r * scale, -s_.shape_r * scale, s_.shape_zlo * scale);
    s.shi = Eigen::Vector3d(s_.shape_r * scale, s_.shape_r * scale, s_.shape_zhi * scale);
  }
  s.ulo = s.slo;
  s.uhi = s.shi;
  if (s_.wind) {
    for (int k = 0; k < DownwashModel::kSlabs; ++k) model_.slab_box(k, uj, s.blo[k], s.bhi[k]);
    Eigen::Vector3d jlo = s.blo[0], jhi = s.bhi[0];
    for (int k = 1; k < DownwashModel::kSlabs; ++k) {
      jlo = jlo.cwiseMin(s.blo[k]);
      jhi = jhi.cwiseMax(s.bhi[k]);
    }
    s.ulo = s_.shape ? jlo.cwiseMin(s.slo) : jlo;
    s.uhi = s_.shape ? jhi.cwiseMax(s.shi) : jhi;
  }
}

void NeighborLists::build_shared(const SwarmState& state, int parts) {
  ++builds_;
  built_.p = state.p;
  built_.v = state.v;
  grid_.build(state.p, s_.cell);  // positions as of this build: the reference of the skin
  grid_.split(parts, bounds_);
  if (!(s_.wind || s_.shape)) return;
  reach_.resize(s_.n);
  for (int j = 0; j < s_.n; ++j) {
    SourceReach& r = reach_[j];
    source_reach(state.v[j], r);
    reach_lo_ = j == 0 ? r.ulo : reach_lo_.cwiseMin(r.ulo);
    reach_hi_ = j == 0 ? r.uhi : reach_hi_.cwiseMax(r.uhi);
  }
  // The grid keeps the drones inside a query box exactly, but the box's corners are rounded: widen
  // it by far more than that, near_box() decides.
  reach_lo_.array() -= s_.skin + kSkinSlack;
  reach_hi_.array() += s_.skin + kSkinSlack;
}

// Each receiver searches around itself: the sources that can reach it lie in the union of all
// sources' reach boxes, mirrored, around it.
void NeighborLists::build_receivers(const SwarmState& state, int begin, int end, ReceiverLists& out) const {
  out.begin = begin;
  out.jet_begin.assign(1, 0);
  out.shape_begin.assign(1, 0);
  out.jet_sources.clear();
  out.shape_sources.clear();
  const bool search = s_.wind || s_.shape;
  const Eigen::Vector3d& lo = reach_lo_;
  const Eigen::Vector3d& hi = reach_hi_;
  for (int i = begin; i < end; ++i) {
    if (search) {
      const Eigen::Vector3d& qi = state.p[i];
      const std::size_t jets_from = out.jet_sources.size(), shapes_from = out.shape_sources.size();
      const bool pushed = s_.wind && !s_.scripted[i];
      grid_.for_each_in_box(qi.x() - hi.x(), qi.x() - lo.x(), qi.y() - hi.y(), qi.y() - lo.y(), qi.z() - hi.z(),
                            qi.z() - lo.z(), [&](int j) {
                              if (j == i) return;
                              const SourceReach& s = reach_[j];
                              const Eigen::Vector3d d = qi - state.p[j];
                              if (pushed)
                                for (int k = 0; k < DownwashModel::kSlabs; ++k)
                                  if (near_box(s.blo[k], s.bhi[k], d)) {
                                    out.jet_sources.push_back(j);
                                    break;
                                  }
                              if (s_.shape && near_box(s.slo, s.shi, d)) out.shape_sources.push_back(j);
                            });
      sort_tail(out.jet_sources, jets_from);
      sort_tail(out.shape_sources, shapes_from);
    }
    out.jet_begin.push_back(static_cast<int>(out.jet_sources.size()));
    out.shape_begin.push_back(static_cast<int>(out.shape_sources.size()));
  }
}

// The pairs within sep_r + skin on every axis whose home cell lies in the part; those farther
// apart than any cut before the next build can be (see pair_cut) go to the back, out of `live`.
void NeighborLists::build_pairs(const SwarmState& state, int part, double min_separation, NearPairs& out) const {
  out.pairs.clear();
  grid_.for_each_close_pair(s_.sep_r + s_.skin, bounds_[part], bounds_[part + 1], [&](int i, int j) {
    out.pairs.push_back(NearPair{i, j, (state.p[j] - state.p[i]).norm()});
  });
  const double bound =
      std::max(std::min(min_separation, s_.sep_r), s_.collide_reach) + std::sqrt(3.0) * s_.skin + 2.0 * kSkinSlack;
  const auto far = std::partition(out.pairs.begin(), out.pairs.end(),
                                  [&](const NearPair& np) { return !(np.built_distance > bound); });
  out.live = static_cast<std::size_t>(far - out.pairs.begin());
}

}  // namespace windres::sim
